// A take's segmentation (annotate/segment_take.h) into the catalog: its label proposals become
// proposed clips and its foot contacts keyframe events, written by the rules of ClipStore
// (confirmed clips are never touched; re-detection replaces the contact events).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "annotate/segment_take.h"
#include "core/result.h"
#include "db/clips.h"

namespace mogra {

// What a segmentation writes to one take; small, so a command can compute every take before it
// takes the write lock.
struct SegmentedTake {
  int64_t take_id = 0;
  std::vector<NewClip> clips;  // proposed, origin "segment:<method>", with the rules' confidence
  std::vector<Event>
      events;  // contact_left/right at each contact start, lift_left/right at its end
};

SegmentedTake ToSegmentedTake(int64_t take_id, const TakeSegmentation& segmentation,
                              SegmentMethod method);

// The kinds of the events a segmentation owns (ReplaceEvents replaces exactly these).
const std::vector<std::string>& ContactEventKinds();

// Replaces the take's contact events and its proposals (ClipStore::ReplaceEvents, then
// ReplaceProposed with `mode`) as part of `command`.
Result<SegmentResult> StoreSegmentation(ClipStore& store, const SegmentedTake& take,
                                        const std::string& command, SegmentMode mode);

}  // namespace mogra
