#include "annotate/segment_take.h"

#include <utility>

#include "annotate/session_gaits.h"

namespace mogra {

std::string_view SegmentMethodName(SegmentMethod method) {
  return method == SegmentMethod::kSpeed ? "speed" : "contacts";
}

std::optional<SegmentMethod> SegmentMethodFromName(std::string_view name) {
  if (name == "contacts") return SegmentMethod::kContacts;
  if (name == "speed") return SegmentMethod::kSpeed;
  return std::nullopt;
}

Result<TakeSegmentation> SegmentTake(const Take& take, const SegmentTakeOptions& options) {
  auto feet = FindFootJoints(take.skeleton);
  if (!feet) return feet.error();
  auto contacts = DetectContacts(take, *feet);
  if (!contacts) return contacts.error();
  TakeSegmentation out;
  if (options.method == SegmentMethod::kContacts) {
    for (const HalfCycle& half :
         SegmentHalfCycles(*contacts, take.motion.frame_time(), options.half_cycles)) {
      out.ranges.push_back(half.range);
    }
  } else {
    auto cut = SegmentBySpeed(take, *feet, options.speed);
    if (!cut) return cut.error();
    out.ranges = std::move(*cut);
  }
  auto track = ComputeBodyTrack(take, *feet);
  if (!track) return track.error();
  out.measures = MeasureClips(*track, *contacts, out.ranges);
  out.proposals = LabelSession(out.measures, options.rules);
  out.feet = *feet;
  out.contacts = std::move(*contacts);
  return out;
}

void LabelSessionTakes(std::span<TakeSegmentation* const> takes, const RuleOptions& options) {
  std::vector<ClipMeasures> all;
  for (const TakeSegmentation* take : takes) {
    all.insert(all.end(), take->measures.begin(), take->measures.end());
  }
  std::vector<LabelProposal> labels = LabelSession(all, options);
  size_t next = 0;
  for (TakeSegmentation* take : takes) {
    take->proposals.assign(
        std::make_move_iterator(labels.begin() + static_cast<std::ptrdiff_t>(next)),
        std::make_move_iterator(labels.begin() +
                                static_cast<std::ptrdiff_t>(next + take->measures.size())));
    next += take->measures.size();
  }
}

}  // namespace mogra
