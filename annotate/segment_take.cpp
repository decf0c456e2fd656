#include "annotate/segment_take.h"

#include <utility>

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
  out.proposals = ProposeLabels(*track, *contacts, out.ranges, options.rules);
  out.feet = *feet;
  out.contacts = std::move(*contacts);
  return out;
}

}  // namespace mogra
