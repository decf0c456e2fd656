// What a person watching a synthesised scene would check (issue 13), measured on the final
// motions (scene_bodies.h) and the ball (ball_track.h): the report, the benchmark and the tests
// all read these.
//
//   frozen fraction  frames whose body did not move (no body point travelled 1 mm since the
//                    previous frame), per player: a held pose
//   coverage         a defender who marks an attacker: the fraction of frames in which it is
//                    within 2.5 m of the mark and faces it within 45° (the hip line's normal),
//                    over the frames where the diagram gives it no other instruction (before
//                    SceneEvaluator::DefendUntil), and over all frames
//   penetration      the deepest overlap of two players' bodies at any frame (capsules)
//   hand to ball     the largest ball-centre-to-palm distance at releases and catches
//   foot contacts    ankle speed on the ground during contacts, m/s (FootSliding × frame rate)
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/motion.h"
#include "synth/ball_track.h"
#include "synth/clip_library.h"
#include "synth/problem.h"
#include "synth/scene_bodies.h"
#include "synth/scene_motion.h"

namespace mogra {

inline constexpr float kFrozenMetres = 0.001f;
inline constexpr float kCoverageMetres = 2.5f;
inline constexpr float kCoverageDegrees = 45.0f;

struct PlayerMeasures {
  double frozen_fraction = 0;
  double coverage = -1;      // -1: not a marking defender (or never uninstructed)
  double coverage_all = -1;  // the same over every frame
  double foot_contact_speed_mps = 0;
  double added_root_speed_mps = 0;  // post-processing's, PostProcessReport::max_added_speed_mps
};

struct SceneMeasures {
  std::vector<PlayerMeasures> players;
  double max_frozen_fraction = 0;
  double min_coverage = -1;  // over marking defenders; -1 without any
  double min_coverage_all = -1;
  double max_penetration_m = 0;
  std::string penetration_where;  // "A1 right hand / D1 torso at frame 31"
  double max_hand_ball_m = 0;
  double max_ball_penetration_m = 0;
  double max_added_root_speed_mps = 0;
  double foot_contact_speed_mps = 0;  // mean over players, weighted by contact frames
};

// `defend_until`: per player, the first frame with a diagram instruction (DefendUntil).
SceneMeasures MeasureScene(const SynthesisProblem& problem, const SceneBodies& bodies,
                           std::span<const Motion> motions, std::span<const PostProcessReport> post,
                           const BallTrack& ball, const Skeleton& skeleton,
                           std::span<const uint32_t> defend_until);

// The fraction of frames of one player whose body did not move (kFrozenMetres).
double FrozenFraction(const SceneBodies& bodies, uint32_t player);

// The same foot-contact speed over the library's full clips (the source captures, retargeted):
// what a captured person's feet do.
double SourceFootContactSpeed(const ClipLibrary& library);

}  // namespace mogra
