// Semantic rules (paper §3): constraints a terminal's clip instances must satisfy in a scene.
// The grammar file attaches them to terminals (grammar.h); synthesis evaluates them (issue 6).
//
//   function  arguments                      meaning at the clip (frame: start or end of the clip)
//   pos       ([start|end,] point)           root on the ground at `point` (f_pos)
//   dir       (target)                       facing towards `target` (f_dir)
//   synch     (target, events, dt)           `target`'s event within dt of this clip's event
//   dist      (target, band)                 root-to-target distance inside `band` (f_dist)
//   line      (a, b)                         root on the segment from a to b (f_line)
//
// Targets are identifiers resolved by the scene: receiver, passer, opponent, rim, object, ball,
// teammate, or a diagram point (p0, p1, …). Distances are stored in metres and times in seconds
// (or frames, when written in frames); `dt` may also be a name the scene computes (Δt, the ball's
// flight time).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mogra {

enum class RuleFunction { kPos, kDir, kSynch, kDist, kLine };

const char* RuleFunctionName(RuleFunction function);

// A distance band: near < d < far (either side may be open). Bare "2.5 m" means d <= 2.5 m.
struct DistanceBand {
  std::optional<double> near_m, far_m;  // metres
};

// A time offset: a number of seconds, a number of frames, or a quantity the scene computes.
struct TimeOffset {
  enum class Kind { kSeconds, kFrames, kNamed } kind = Kind::kSeconds;
  double value = 0.0;  // seconds or frames
  std::string name;    // kNamed: "Δt", "flight", …
};

struct SemanticRule {
  RuleFunction function = RuleFunction::kDir;
  std::string target;               // dir, dist, synch, pos (the point), line (a)
  std::string second_target;        // line: b
  bool at_start = false;            // pos: start or end frame of the clip
  std::vector<std::string> events;  // synch: the target's event kinds (any of them)
  TimeOffset offset;                // synch
  DistanceBand band;                // dist
};

// "dist(rim, > 1.5 m)" and the like, for reports.
std::string FormatRule(const SemanticRule& rule);

}  // namespace mogra
