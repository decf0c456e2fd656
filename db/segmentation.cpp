#include "db/segmentation.h"

#include <utility>

namespace mogra {

SegmentedTake ToSegmentedTake(int64_t take_id, const TakeSegmentation& segmentation,
                              SegmentMethod method) {
  SegmentedTake out;
  out.take_id = take_id;
  const std::string origin = "segment:" + std::string(SegmentMethodName(method));
  for (const LabelProposal& proposal : segmentation.proposals) {
    if (proposal.range.end <= proposal.range.first) continue;
    NewClip clip;
    clip.take_id = take_id;
    clip.first = proposal.range.first;
    clip.end = proposal.range.end;
    clip.symbol = proposal.symbol;
    clip.confidence = proposal.confidence;
    clip.origin = origin;
    out.clips.push_back(std::move(clip));
  }
  const Contacts& contacts = segmentation.contacts;
  for (const auto& [foot, side] :
       {std::pair{&contacts.left, "left"}, std::pair{&contacts.right, "right"}}) {
    for (const ClipRange& interval : foot->intervals) {
      out.events.push_back(
          {0, take_id, interval.first, std::string("contact_") + side, "contacts"});
      if (interval.end < foot->in_contact.size()) {
        out.events.push_back({0, take_id, interval.end, std::string("lift_") + side, "contacts"});
      }
    }
  }
  return out;
}

const std::vector<std::string>& ContactEventKinds() {
  static const std::vector<std::string> kKinds = {"contact_left", "contact_right", "lift_left",
                                                  "lift_right"};
  return kKinds;
}

Result<SegmentResult> StoreSegmentation(ClipStore& store, const SegmentedTake& take,
                                        const std::string& command, SegmentMode mode) {
  auto events = store.ReplaceEvents(take.take_id, ContactEventKinds(), take.events, command);
  if (!events) return events.error();
  return store.ReplaceProposed(take.take_id, take.clips, command, mode);
}

}  // namespace mogra
