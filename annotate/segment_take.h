// The segmentation pipeline of a take, once: feet → contacts → clip ranges (half cycles or speed
// valleys) → rule label proposals. `mogra segment`, the label accuracy bench and any other
// front end call this, so the method a user runs is the method the bench measures. The rule
// labels of a take alone treat it as its own session; LabelSessionTakes relabels the takes of
// one session together, from the session's speeds (annotate/session_gaits.h).
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "annotate/rules.h"
#include "annotate/segment.h"
#include "body/body_joints.h"
#include "body/contacts.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/take.h"

namespace mogra {

enum class SegmentMethod : uint8_t {
  kContacts,  // half cycles between alternating foot strikes (SegmentHalfCycles)
  kSpeed,     // valleys of whole-body speed (SegmentBySpeed)
};

// "contacts", "speed", and back (a --method option; a clip's origin is "segment:" + the name).
std::string_view SegmentMethodName(SegmentMethod method);
std::optional<SegmentMethod> SegmentMethodFromName(std::string_view name);

struct SegmentTakeOptions {
  SegmentMethod method = SegmentMethod::kContacts;
  HalfCycleOptions half_cycles;
  SpeedSegmentOptions speed;
  RuleOptions rules;
};

struct TakeSegmentation {
  FootJoints feet;
  Contacts contacts;
  std::vector<ClipRange> ranges;         // the segmenter's cuts, in order
  std::vector<ClipMeasures> measures;    // one per range (MeasureClips), in order
  std::vector<LabelProposal> proposals;  // one per measure (LabelSession), in order
};

// Fails when the skeleton has no legs (FindFootJoints) or the options are inconsistent.
Result<TakeSegmentation> SegmentTake(const Take& take, const SegmentTakeOptions& options = {});

// Relabels the takes of one capture session together: LabelSession over all their measures,
// each take's proposals replaced by its share. What `mogra segment` does per session.
void LabelSessionTakes(std::span<TakeSegmentation* const> takes, const RuleOptions& options);

}  // namespace mogra
