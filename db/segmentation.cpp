#include "db/segmentation.h"

#include <utility>

namespace mogra {

NewClip ProposedClip(int64_t take_id, ClipRange range, const std::string& symbol, double confidence,
                     const std::string& origin) {
  NewClip clip;
  clip.take_id = take_id;
  clip.first = range.first;
  clip.end = range.end;
  clip.symbol = symbol;
  clip.confidence = confidence;
  clip.origin = origin;
  return clip;
}

SegmentedTake ToSegmentedTake(int64_t take_id, const TakeSegmentation& segmentation,
                              SegmentMethod method) {
  SegmentedTake out;
  out.take_id = take_id;
  const std::string origin = "segment:" + std::string(SegmentMethodName(method));
  for (const LabelProposal& proposal : segmentation.proposals) {
    if (proposal.range.end <= proposal.range.first) continue;
    out.clips.push_back(
        ProposedClip(take_id, proposal.range, proposal.symbol, proposal.confidence, origin));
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

std::string RuleSessionKey(const TakeRecord& take) {
  if (take.session) return "session:" + *take.session;
  if (take.performer) return "performer:" + *take.performer;
  return "";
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
