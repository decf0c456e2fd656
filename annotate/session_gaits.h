// The gaits of a capture session, from its own speeds: which of its clips are walk-like and
// which run-like, and whether its run-like clips split into runs and dashes. The rule labels
// (annotate/rules.h) of every front end come from LabelSession: `mogra segment` labels each
// session's takes together (annotate/segment_take.h LabelSessionTakes), and the label bench
// labels each held-out style as one session.
//
// Why the session: a dash is a run that is fast *for this performer in this session*. Across
// Bandai Namco dataset 1's styles runs go 1.6–3.5 m/s and dashes 2.5–4.2 m/s, so no speed
// threshold separates them, while within every style the dashes are the faster group. Speeds
// are compared as log(froude_speed), so the splits do not change when a body is scaled.
//
//  - Walk or run: a clip whose stride shows flight (both feet off the ground) is run-like; one
//    without is run-like from the prior run_froude_speed (Fr 0.56, where people switch gait).
//    Not from the session: a walk/run cut at the midpoint of the session's flight and grounded
//    medians was tried on Bandai Namco dataset 1 and called 26 fast walks runs (a session's slow
//    walk-backs pull its grounded median down) while saving 9 of 10 slow jogs without flight.
//  - Run or dash: the run-like clips' log speeds are cut in two where the within-group variance
//    is smallest (Otsu's 1-D two-cluster split). The split is kept when the faster group is
//    min_speed_ratio times as fast as the slower (geometric means) and the smaller group has
//    min_group_clips and min_group_fraction of the clips; then the slower group runs and the
//    faster dashes. A spread measure (Ashman's D) was tried first and is no test here: the
//    Otsu halves of one gait's few clips score as high as two gaits (D 2.4–20 against 3.8–10.7
//    on Bandai Namco dataset 1), while the speed ratio keeps them apart (one gait's halves
//    1.02–1.3, mostly from accelerating first strides, which the group-size rules catch; a
//    style's runs against its dashes 1.22–1.78). Otherwise the clips are one gait: run or dash by
//    the prior bands when the group's median lies clearly in one, else undecided ("run/dash?",
//    core/label_choice.h).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "annotate/rules.h"

namespace mogra {

// A 1-D split of values in two groups.
struct TwoGroupSplit {
  float threshold = 0.0f;  // low group < threshold <= high group
  float gap = 0.0f;        // high_mean − low_mean (0 when there are not two groups)
  size_t low = 0, high = 0;
  float low_mean = 0.0f, high_mean = 0.0f, low_spread = 0.0f, high_spread = 0.0f;
};

// Otsu's split of `values` (any order): the cut minimising the summed within-group variance.
TwoGroupSplit SplitInTwo(std::span<const float> values);

enum class RunGroups : uint8_t {
  kNone,       // the session has no run-like clip
  kSplit,      // two groups: runs below the threshold, dashes from it
  kAllRun,     // one group, clearly run speed
  kAllDash,    // one group, clearly dash speed
  kUndecided,  // one group between the prior bands: "run/dash?"
};

struct SessionGaits {
  // Walk or run for clips without flight.
  float walk_run_log_threshold = 0.0f;  // log speed from which a clip without flight runs
  // Run or dash.
  RunGroups run_groups = RunGroups::kNone;
  TwoGroupSplit run_split;      // of the run-like clips' log(froude_speed)
  float run_log_median = 0.0f;  // of the run-like clips
  size_t moving = 0, run_like = 0;
};

// The session's gaits from its clips' measures (any order, any takes of the session).
SessionGaits AnalyseSessionGaits(std::span<const ClipMeasures> clips,
                                 const RuleOptions& options = {});

// One proposal per clip, in order, from the session's gaits (AnalyseSessionGaits of `clips`).
std::vector<LabelProposal> LabelSession(std::span<const ClipMeasures> clips,
                                        const RuleOptions& options = {});

}  // namespace mogra
