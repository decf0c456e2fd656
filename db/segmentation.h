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
#include "db/library.h"

namespace mogra {

// What a segmentation writes to one take; small, so a command can compute every take before it
// takes the write lock.
struct SegmentedTake {
  int64_t take_id = 0;
  std::vector<NewClip> clips;  // proposed, origin "segment:<method>", with the rules' confidence
  std::vector<Event>
      events;  // contact_left/right at each contact start, lift_left/right at its end
};

// A segmenter's proposed clip of a take: [range.first, range.end) with a symbol, the
// segmenter's confidence and its origin ("segment:contacts", "segment:examples", …).
NewClip ProposedClip(int64_t take_id, ClipRange range, const std::string& symbol, double confidence,
                     const std::string& origin);

SegmentedTake ToSegmentedTake(int64_t take_id, const TakeSegmentation& segmentation,
                              SegmentMethod method);

// Which takes the rule labels treat as one capture session (LabelSessionTakes): the take's
// session, else its performer, else one group of every take with neither. Speeds are
// normalised by each body's leg length, so a group of several performers still labels sanely.
std::string RuleSessionKey(const TakeRecord& take);

// The kinds of the events a segmentation owns (ReplaceEvents replaces exactly these).
const std::vector<std::string>& ContactEventKinds();

// Replaces the take's contact events and its proposals (ClipStore::ReplaceEvents, then
// ReplaceProposed with `mode`) as part of `command`.
Result<SegmentResult> StoreSegmentation(ClipStore& store, const SegmentedTake& take,
                                        const std::string& command, SegmentMode mode);

}  // namespace mogra
