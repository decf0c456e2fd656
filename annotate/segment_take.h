// The segmentation pipeline of a take, once: feet → contacts → clip ranges (half cycles or speed
// valleys) → rule label proposals. `mogra segment`, the label accuracy bench and any other
// front end call this, so the method a user runs is the method the bench measures.
#pragma once

#include <optional>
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
  std::vector<LabelProposal> proposals;  // one per range (ProposeLabels), in order
};

// Fails when the skeleton has no legs (FindFootJoints) or the options are inconsistent.
Result<TakeSegmentation> SegmentTake(const Take& take, const SegmentTakeOptions& options = {});

}  // namespace mogra
