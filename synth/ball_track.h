// The ball (issue 13): where it is at every frame of a synthesised scene, drawn from the final
// motions' hands (scene_bodies.h).
//
//   held      in the holder's hands: between both palms when they are within 30 cm of each
//             other, else 11 cm beyond the palm along the arm (shoulder → palm);
//   dribbled  during the holder's dribble actions, per cycle of the dribbling hand: caught at
//             the hand's high point, pushed down with it, released at its low point (found
//             per hand: the other may hang lower), bounced on the floor (the "bounce" event, on
//             a frame) and caught again at the next high point, on two free-fall parabolas; a
//             crossover's low and high points belong to either hand;
//   passed    from the passer's hand at its clip's release event to the receiver's hand at the
//             catch event, on the free-fall parabola of that duration; when that arc runs
//             through a body, as a bounce pass (floor contact at 60 % of the way) when that
//             one is clear;
//   shot      from the release to the rim's centre (3.05 m up) in ShotFlightSeconds, then
//             through the net and bouncing under the basket.
// At every frame the ball is then pushed out of every body it does not touch (all but the
// holder's hands and forearms, and those of a player within 2 frames of one of its events):
// a held ball out of its holder's hip and of a defender's torso against the holder's hand, a
// flight round the passer's trunk and round a player crossing its path.
// Every event (release, catch, bounce, rim) records the distance from the ball's centre to the
// nearest palm of the player involved (after that push), and every frame the deepest overlap of
// the ball with a body it does not touch (0 unless a push could not clear it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "grammars/grammar.h"
#include "synth/problem.h"
#include "synth/scene.h"
#include "synth/scene_bodies.h"

namespace mogra {

inline constexpr float kBallRadius = 0.12f;
inline constexpr float kRimHeight = 3.05f;

// Seconds from a shot's release to the rim, by its horizontal distance to the rim: about 1 s
// for a jump shot from 5 m, 0.56 s for a layup from 1 m (0.45 + 0.11·d; arcs near 50°).
double ShotFlightSeconds(float distance_m);

struct BallFlight {
  uint32_t release_frame = 0, catch_frame = 0;
  std::string from, to;  // player ids; `to` is "rim" for a shot
  glm::vec3 start{0.0f}, end{0.0f};
  int32_t bounce_frame = -1;  // a bounce pass's floor contact, else -1
};

struct BallEvent {
  std::string kind;  // "release", "catch", "bounce", "rim"
  uint32_t frame = 0;
  std::string player;           // who releases, catches or dribbles ("" at the rim)
  double hand_distance_m = -1;  // ball centre to the nearest palm; -1 for bounce and rim
};

struct BallTrack {
  std::vector<glm::vec3> position;  // per scene frame
  std::vector<int32_t> holder;      // per frame: the player holding it, -1 while it flies
  std::vector<BallFlight> flights;
  std::vector<BallEvent> events;
  double max_hand_distance_m = 0;  // over releases and catches
  double max_body_penetration_m = 0;
  uint32_t penetration_frame = 0;
  std::string penetration_where;  // "D1 head at frame 40" when max_body_penetration_m > 0
};

// `scene` is the sampler's scene (its actions and events place the passes, shots and dribbles);
// `bodies` the final motions' bodies, one frame per scene frame.
BallTrack ComputeBallTrack(const SynthesisProblem& problem, const Grammar& grammar,
                           const SceneEvaluator& evaluator, const Scene& scene,
                           const SceneBodies& bodies, double frame_time);

}  // namespace mogra
