#include "synth/ball_track.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

namespace mogra {
namespace {

constexpr float kGravity = 9.81f;
constexpr float kTwoHands = 0.30f;           // palms closer than this hold the ball between them
constexpr float kPalmToCentre = 0.11f;       // one hand: the ball's centre beyond the palm
constexpr float kHandSwitch = 0.10f;         // the other hand must be this much farther ahead
constexpr float kDribbleProminence = 0.04f;  // a low point lies this far below its neighbours
constexpr uint32_t kDribbleWindow = 6;       // frames either side of a low point
constexpr uint32_t kDribbleSpacing = 6;      // frames between two low points at least
constexpr float kDribbleBounceAt = 0.45f;    // pushed down: the floor comes before half-way
constexpr float kBouncePassAt = 0.6f;        // fraction of the way a bounce pass hits the floor
constexpr float kRestitution = 0.6f;         // the ball under the basket after a shot
constexpr float kNetSpeed = 1.5f;            // m/s down out of the net
constexpr float kRollSpeed = 0.4f;           // m/s away from the basket after the net
constexpr uint32_t kContactFrames = 2;       // arms touch the ball this close to an event

// One hand: 11 cm beyond the palm, along the arm (shoulder → palm) turned away from the body
// (the horizontal direction from the pelvis to the palm), so that the ball lies in front of an
// outstretched hand, under and outside a hand that dribbles, beside a hand that hangs.
glm::vec3 OneHand(const SceneBodies& bodies, uint32_t p, uint32_t f, int side) {
  const glm::vec3 palm = bodies.palm(p, f, side);
  glm::vec3 arm = palm - bodies.shoulder(p, f, side);
  const float length = glm::length(arm);
  if (length > 1e-4f) arm /= length;
  const glm::vec2 pelvis = bodies.pelvis(p, f);
  glm::vec3 out(palm.x - pelvis.x, 0.0f, palm.z - pelvis.y);
  const float reach = glm::length(out);
  if (reach > 1e-4f) out /= reach;
  glm::vec3 direction = arm + out;
  const float d = glm::length(direction);
  return d > 1e-4f ? palm + direction * (kPalmToCentre / d) : palm;
}

// The ball in player p's hands at frame f; `side` carries the hand chosen at the previous frame
// (0: none yet) so that the ball does not flicker between hands.
glm::vec3 InHand(const SceneBodies& bodies, uint32_t p, uint32_t f, int& side) {
  const glm::vec3 left = bodies.palm(p, f, -1), right = bodies.palm(p, f, 1);
  if (glm::length(left - right) < kTwoHands) return 0.5f * (left + right);
  // One hand: the one farther ahead of the pelvis along the facing (the ball is in front).
  const float heading = bodies.heading(p, f);
  const glm::vec3 forward(std::sin(heading), 0.0f, std::cos(heading));
  const glm::vec2 pelvis = bodies.pelvis(p, f);
  const glm::vec3 base(pelvis.x, 0.0f, pelvis.y);
  const float ahead_left = glm::dot(left - base, forward);
  const float ahead_right = glm::dot(right - base, forward);
  if (side == 0) side = ahead_left > ahead_right ? -1 : 1;
  if (side < 0 && ahead_right > ahead_left + kHandSwitch) side = 1;
  if (side > 0 && ahead_left > ahead_right + kHandSwitch) side = -1;
  return OneHand(bodies, p, f, side);
}

float NearestPalm(const SceneBodies& bodies, uint32_t p, uint32_t f, const glm::vec3& ball) {
  return std::min(glm::length(ball - bodies.palm(p, f, -1)),
                  glm::length(ball - bodies.palm(p, f, 1)));
}

// Free fall from a (t = 0) to b (t = duration): a straight line in the ground plane and a
// parabola of curvature −g in height.
glm::vec3 Arc(const glm::vec3& a, const glm::vec3& b, float duration, float t) {
  const float u = duration > 0.0f ? t / duration : 1.0f;
  glm::vec3 p = glm::mix(a, b, u);
  p.y += 0.5f * kGravity * t * (duration - t);
  return p;
}

// Two free falls meeting on the floor at time `bounce`.
glm::vec3 BounceArc(const glm::vec3& a, const glm::vec3& b, float duration, float bounce, float t) {
  glm::vec3 floor = glm::mix(a, b, duration > 0.0f ? bounce / duration : 0.0f);
  floor.y = kBallRadius;
  return t < bounce ? Arc(a, floor, bounce, t) : Arc(floor, b, duration - bounce, t - bounce);
}

struct Exchange {
  uint32_t release = 0, arrive = 0;
  uint32_t from = 0, to = kNoCharacter;  // to = kNoCharacter: a shot at the rim
};

// The deepest overlap of the ball with any body at frame f: the arms of `holder` (and of the
// players in `touching`) are skipped, they hold or touch it.
float BallPenetration(const SceneBodies& bodies, const glm::vec3& ball, uint32_t f, int32_t holder,
                      uint32_t touching_a, uint32_t touching_b, uint32_t* player,
                      uint16_t* capsule) {
  const uint64_t arms = ArmCapsules(bodies.model, -1) | ArmCapsules(bodies.model, 1);
  float best = 0.0f;
  for (uint32_t p = 0; p < bodies.players; ++p) {
    const bool touches = static_cast<int32_t>(p) == holder || p == touching_a || p == touching_b;
    uint16_t which = 0;
    const float depth = SpherePenetration(bodies.model, bodies.at(p, f), ball, kBallRadius,
                                          touches ? arms : 0, &which);
    if (depth > best) {
      best = depth;
      if (player) *player = p;
      if (capsule) *capsule = which;
    }
  }
  return best;
}

// Pushes the ball out of capsule `which` of `body` (by `depth`, plus 5 mm) along the normal
// from the capsule's axis; a ball centred on the axis goes out horizontally from the pelvis.
void PushOut(const SceneBodies& bodies, uint32_t p, uint32_t f, uint16_t which, float depth,
             glm::vec3& ball) {
  const std::span<const glm::vec3> body = bodies.at(p, f);
  const BodyCapsule& c = bodies.model.capsules[which];
  const glm::vec3 a = body[c.a], axis = body[c.b] - a;
  const float length2 = glm::dot(axis, axis);
  const float t =
      length2 > 1e-8f ? std::clamp(glm::dot(ball - a, axis) / length2, 0.0f, 1.0f) : 0.0f;
  glm::vec3 normal = ball - (a + t * axis);
  if (glm::length(normal) < 1e-4f) {
    const glm::vec2 pelvis = bodies.pelvis(p, f);
    normal = glm::vec3(ball.x - pelvis.x, 0.0f, ball.z - pelvis.y);
    if (glm::length(normal) < 1e-4f) normal = glm::vec3(1.0f, 0.0f, 0.0f);
  }
  ball += glm::normalize(normal) * (depth + 0.005f);
}

// The players whose arms touch the ball at frame g besides its holder: those at one of its
// events (a release, a catch, a dribble's) within kContactFrames.
std::pair<uint32_t, uint32_t> TouchingAt(const SynthesisProblem& problem,
                                         std::span<const BallEvent> events, uint32_t g) {
  uint32_t touching_a = kNoCharacter, touching_b = kNoCharacter;
  for (const BallEvent& e : events) {
    if (e.player.empty() || e.frame + kContactFrames < g || e.frame > g + kContactFrames) continue;
    for (uint32_t c = 0; c < problem.characters.size(); ++c) {
      if (problem.characters[c].id != e.player) continue;
      (touching_a == kNoCharacter ? touching_a : touching_b) = c;
    }
  }
  return {touching_a, touching_b};
}

// Every frame, the ball out of every body it does not touch (the defender leaning on a holder's
// hand, the passer's trunk behind a release, a cutter crossing a pass): a projection onto the
// space outside the bodies, so that the track stays continuous as the bodies move (the push
// grows from 0 as a body enters the ball's path). A few passes, since leaving one capsule can
// enter another; the floor bounds the ball from below.
void KeepClearOfEveryBody(const SynthesisProblem& problem, const SceneBodies& bodies,
                          BallTrack& out) {
  for (uint32_t g = 0; g < out.position.size(); ++g) {
    // Named copies, not structured bindings: a lambda below captures them (clang 14 cannot).
    const std::pair<uint32_t, uint32_t> touching = TouchingAt(problem, out.events, g);
    const uint32_t touching_a = touching.first, touching_b = touching.second;
    glm::vec3& ball = out.position[g];
    const glm::vec3 before = ball;
    auto depth_at = [&](const glm::vec3& at, uint32_t* player, uint16_t* capsule) {
      return BallPenetration(bodies, at, g, out.holder[g], touching_a, touching_b, player, capsule);
    };
    float depth = 0.0f;
    for (int pass = 0; pass < 6; ++pass) {
      uint32_t player = 0;
      uint16_t capsule = 0;
      depth = depth_at(ball, &player, &capsule);
      if (depth <= 0.0f) break;
      PushOut(bodies, player, g, capsule, depth, ball);
      ball.y = std::max(ball.y, kBallRadius);
    }
    if (depth <= 0.0f || depth_at(ball, nullptr, nullptr) <= 0.0f) continue;
    // Pinned between two bodies (a defender's chest against the holder's): the nearest clear
    // place among 26 directions, 1 cm steps up to 30 cm; else the normals' result stays.
    for (int step = 1; step <= 30; ++step) {
      float clear_at = -1.0f;
      glm::vec3 best = ball;
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            glm::vec3 at = before + glm::normalize(glm::vec3(dx, dy, dz)) * (0.01f * step);
            at.y = std::max(at.y, kBallRadius);
            if (depth_at(at, nullptr, nullptr) > 0.0f) continue;
            const float moved = glm::length(at - before);
            if (clear_at < 0.0f || moved < clear_at) clear_at = moved, best = at;
          }
        }
      }
      if (clear_at >= 0.0f) {
        ball = best;
        break;
      }
    }
  }
}

// Dribbling: player p holds the ball over [begin, end) and dribbles it (see the header).
void Dribble(const SceneBodies& bodies, const SynthesisProblem& problem, uint32_t p, uint32_t begin,
             uint32_t end, double frame_time, BallTrack& out) {
  if (end <= begin + 2 * kDribbleWindow) return;
  const uint32_t n = end - begin;
  // Low points, per hand (the other hand may hang lower and still): a local minimum of that
  // palm's height at least kDribbleProminence below its highest point on either side within
  // the window; of two low points closer than kDribbleSpacing frames the lower one stays.
  struct Low {
    uint32_t frame;
    int side;
    float height;
  };
  std::vector<Low> candidates;
  for (int side : {-1, 1}) {
    for (uint32_t i = 1; i + 1 < n; ++i) {
      const float y = bodies.palm(p, begin + i, side).y;
      const uint32_t a = i > kDribbleWindow ? i - kDribbleWindow : 0;
      const uint32_t b = std::min(n - 1, i + kDribbleWindow);
      float before = y, after = y;
      bool minimum = true;
      for (uint32_t k = a; k <= b; ++k) {
        const float yk = bodies.palm(p, begin + k, side).y;
        if (yk < y || (yk == y && k < i)) minimum = false;
        if (k < i) before = std::max(before, yk);
        if (k > i) after = std::max(after, yk);
      }
      if (minimum && before - y >= kDribbleProminence && after - y >= kDribbleProminence)
        candidates.push_back({i, side, y});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Low& x, const Low& y) { return x.frame < y.frame; });
  std::vector<uint32_t> lows;
  std::vector<int> low_side(n, 1);
  for (const Low& c : candidates) {
    if (!lows.empty() && c.frame - lows.back() < kDribbleSpacing) {
      if (c.height >= bodies.palm(p, begin + lows.back(), low_side[lows.back()]).y) continue;
      lows.pop_back();
    }
    lows.push_back(c.frame);
    low_side[c.frame] = c.side;
  }
  if (lows.empty()) return;
  const std::string& id = problem.characters[p].id;
  int side = low_side[lows.front()];
  for (uint32_t i = 0; i <= lows.front(); ++i)
    out.position[begin + i] = OneHand(bodies, p, begin + i, side);
  for (size_t k = 0; k < lows.size(); ++k) {
    const uint32_t release = lows[k];
    const uint32_t bound = k + 1 < lows.size() ? lows[k + 1] : n - 1;
    const int catcher = k + 1 < lows.size() ? low_side[lows[k + 1]] : low_side[release];
    // The catch: the catching hand's high point before the next low point.
    uint32_t grab = bound;
    float high = -1e9f;
    for (uint32_t i = release + 1; i <= bound; ++i) {
      const float y = bodies.palm(p, begin + i, catcher).y;
      if (y > high) high = y, grab = i;
    }
    if (grab <= release + 1) grab = bound;
    if (grab <= release) continue;
    const glm::vec3 start = out.position[begin + release];
    const glm::vec3 finish = OneHand(bodies, p, begin + grab, catcher);
    const float duration = static_cast<float>((grab - release) * frame_time);
    // The floor contact on a frame (a viewer interpolating between keys then shows the ball
    // on the floor), at least one frame after the release and before the catch.
    const float bounce = static_cast<float>(
        std::clamp<double>(std::round(kDribbleBounceAt * (grab - release)), 1.0,
                           static_cast<double>(std::max<uint32_t>(grab - release, 2) - 1)) *
        frame_time);
    for (uint32_t i = release + 1; i < grab; ++i) {
      out.position[begin + i] = BounceArc(start, finish, duration, bounce,
                                          static_cast<float>((i - release) * frame_time));
      out.holder[begin + i] = -1;
    }
    const uint32_t held_to = k + 1 < lows.size() ? lows[k + 1] : n - 1;
    for (uint32_t i = grab; i <= held_to; ++i)
      out.position[begin + i] = OneHand(bodies, p, begin + i, catcher);
    out.events.push_back(
        {"release", begin + release, id, NearestPalm(bodies, p, begin + release, start)});
    out.events.push_back({"bounce",
                          begin + release + static_cast<uint32_t>(std::lround(bounce / frame_time)),
                          id, -1.0});
    out.events.push_back({"catch", begin + grab, id, NearestPalm(bodies, p, begin + grab, finish)});
  }
}

}  // namespace

double ShotFlightSeconds(float distance_m) {
  return 0.45 + 0.11 * std::max(0.0f, distance_m);
}

BallTrack ComputeBallTrack(const SynthesisProblem& problem, const Grammar& grammar,
                           const SceneEvaluator& evaluator, const Scene& scene,
                           const SceneBodies& bodies, double frame_time) {
  BallTrack out;
  const uint32_t frames = bodies.frames;
  if (frames == 0 || bodies.players == 0) return out;
  const float ft = static_cast<float>(frame_time);
  out.position.assign(frames, glm::vec3(problem.rim.x, kBallRadius, problem.rim.y));
  out.holder.assign(frames, -1);

  // Who holds it when: passes (the diagram's synchs with a flight time) and shots.
  std::vector<Exchange> exchanges;
  for (const SynchConstraint& s : problem.synchs) {
    if (!s.flight_time) continue;
    const CharacterState& a = scene.characters[s.character_a];
    const CharacterState& b = scene.characters[s.character_b];
    const int32_t ia = s.role_index_a < a.role_match.size() ? a.role_match[s.role_index_a] : -1;
    const int32_t ib = s.role_index_b < b.role_match.size() ? b.role_match[s.role_index_b] : -1;
    if (ia < 0 || ib < 0) continue;
    const uint32_t release = evaluator.EventFrame(a, static_cast<uint32_t>(ia), s.event_a, true);
    const uint32_t arrive = evaluator.EventFrame(b, static_cast<uint32_t>(ib), s.event_b, false);
    exchanges.push_back({release, std::max(arrive, release + 1), s.character_a, s.character_b});
  }
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    const CharacterState& s = scene.characters[c];
    for (uint32_t a = 0; a < s.actions.size(); ++a) {
      if (!IsShotSymbol(grammar.symbol_name(s.actions[a]))) continue;
      const uint32_t release = evaluator.EventFrame(s, a, "release", true);
      exchanges.push_back(
          {release, std::max(release + 1, evaluator.ShotArrival(s, c)), c, kNoCharacter});
      break;
    }
  }
  std::sort(exchanges.begin(), exchanges.end(),
            [](const Exchange& x, const Exchange& y) { return x.release < y.release; });
  int32_t holder = -1;
  for (uint32_t c = 0; c < problem.characters.size(); ++c) {
    if (problem.characters[c].has_ball) holder = static_cast<int32_t>(c);
  }
  uint32_t f = 0;
  int side = 0;
  auto hold_until = [&](uint32_t last) {  // frames [f, last] in the holder's hands
    for (; f <= last && f < frames; ++f) {
      out.holder[f] = holder;
      out.position[f] = InHand(bodies, static_cast<uint32_t>(holder), f, side);
    }
  };
  bool shot = false;
  glm::vec3 resting(problem.rim.x, kBallRadius, problem.rim.y);
  uint32_t rim_frame = 0;
  for (const Exchange& e : exchanges) {
    if (shot || e.release >= frames) break;
    holder = static_cast<int32_t>(e.from);
    hold_until(e.release);
    const glm::vec3 start = out.position[e.release];
    const std::string& from = problem.characters[e.from].id;
    out.events.push_back(
        {"release", e.release, from, NearestPalm(bodies, e.from, e.release, start)});
    if (e.to == kNoCharacter) {  // the shot
      const glm::vec3 rim(problem.rim.x, kRimHeight, problem.rim.y);
      rim_frame = e.arrive;  // the scene's own (SceneEvaluator::ShotArrival)
      const float duration = (rim_frame - e.release) * ft;
      for (f = e.release + 1; f <= rim_frame && f < frames; ++f)
        out.position[f] = Arc(start, rim, duration, (f - e.release) * ft);
      out.flights.push_back({e.release, rim_frame, from, "rim", start, rim, -1});
      out.events.push_back({"rim", rim_frame, "", -1.0});
      shot = true;
      holder = -1;
      resting = rim;
      break;
    }
    // A pass: the direct arc, or a bounce pass when only that one keeps clear of the bodies.
    int receiver_side = 0;
    const glm::vec3 end = InHand(bodies, e.to, std::min(e.arrive, frames - 1), receiver_side);
    const float duration = (e.arrive - e.release) * ft;
    auto path_depth = [&](bool bounce) {
      float worst = 0.0f;
      for (uint32_t g = e.release + 1; g < e.arrive && g < frames; ++g) {
        const float t = (g - e.release) * ft;
        const glm::vec3 p = bounce ? BounceArc(start, end, duration, kBouncePassAt * duration, t)
                                   : Arc(start, end, duration, t);
        const bool near_release = g <= e.release + kContactFrames;
        const bool near_catch = g + kContactFrames >= e.arrive;
        worst =
            std::max(worst, BallPenetration(bodies, p, g, -1, near_release ? e.from : kNoCharacter,
                                            near_catch ? e.to : kNoCharacter, nullptr, nullptr));
      }
      return worst;
    };
    const bool bounce = path_depth(false) > 0.01f && path_depth(true) < path_depth(false);
    for (f = e.release + 1; f < e.arrive && f < frames; ++f) {
      const float t = (f - e.release) * ft;
      out.position[f] = bounce ? BounceArc(start, end, duration, kBouncePassAt * duration, t)
                               : Arc(start, end, duration, t);
    }
    const int32_t bounce_frame =
        bounce ? static_cast<int32_t>(e.release + std::lround(kBouncePassAt * duration / ft)) : -1;
    out.flights.push_back(
        {e.release, e.arrive, from, problem.characters[e.to].id, start, end, bounce_frame});
    if (bounce) out.events.push_back({"bounce", static_cast<uint32_t>(bounce_frame), from, -1.0});
    holder = static_cast<int32_t>(e.to);
    side = receiver_side;
    f = e.arrive;
    if (f < frames) {
      out.holder[f] = holder;
      out.position[f] = end;
      out.events.push_back(
          {"catch", f, problem.characters[e.to].id, NearestPalm(bodies, e.to, f, end)});
      ++f;
    }
  }
  if (holder >= 0) {
    hold_until(frames - 1);
  } else if (shot) {  // through the net, then bouncing away from the basket under gravity
    glm::vec3 position = resting, velocity(0.0f, -kNetSpeed, 0.0f);
    const glm::vec2 away =
        glm::vec2(out.flights.back().start.x, out.flights.back().start.z) - problem.rim;
    if (glm::length(away) > 1e-3f) {
      const glm::vec2 dir = glm::normalize(away) * kRollSpeed;
      velocity.x = dir.x;
      velocity.z = dir.y;
    }
    for (f = rim_frame + 1; f < frames; ++f) {
      velocity.y -= kGravity * ft;
      position += velocity * ft;
      if (position.y < kBallRadius) {
        position.y = kBallRadius;
        velocity.y = -velocity.y * kRestitution;
      }
      out.position[f] = position;
    }
  }
  // Dribbles: the holder's dribble actions bounce the ball.
  const SymbolId dribble = grammar.find_symbol("dribble");
  for (uint32_t c = 0; c < scene.characters.size() && dribble != kNoSymbol; ++c) {
    const CharacterState& s = scene.characters[c];
    for (uint32_t a = 0; a < s.actions.size();) {
      if (s.actions[a] != dribble) {
        ++a;
        continue;
      }
      uint32_t b = a;
      while (b + 1 < s.actions.size() && s.actions[b + 1] == dribble) ++b;
      const uint32_t begin = s.start_frame[a];
      const uint32_t end =
          std::min(frames, b + 1 < s.actions.size() ? s.start_frame[b + 1] : s.total_frames);
      // Only while c holds the ball throughout.
      bool held = end > begin;
      for (uint32_t g = begin; g < end && held; ++g)
        held = out.holder[g] == static_cast<int32_t>(c);
      if (held) Dribble(bodies, problem, c, begin, end, frame_time, out);
      a = b + 1;
    }
  }
  std::sort(out.events.begin(), out.events.end(),
            [](const BallEvent& x, const BallEvent& y) { return x.frame < y.frame; });
  KeepClearOfEveryBody(problem, bodies, out);
  // The hand at each release and catch, measured on the final track.
  for (BallEvent& e : out.events) {
    if (e.kind != "release" && e.kind != "catch") continue;
    for (uint32_t c = 0; c < problem.characters.size(); ++c) {
      if (problem.characters[c].id == e.player && e.frame < frames)
        e.hand_distance_m = NearestPalm(bodies, c, e.frame, out.position[e.frame]);
    }
  }
  for (const BallEvent& e : out.events)
    out.max_hand_distance_m = std::max(out.max_hand_distance_m, e.hand_distance_m);
  // The ball against every body: the holder's arms, and those of a player at one of its events,
  // touch it.
  for (uint32_t g = 0; g < frames; ++g) {
    const auto [touching_a, touching_b] = TouchingAt(problem, out.events, g);
    uint32_t player = 0;
    uint16_t capsule = 0;
    const float depth = BallPenetration(bodies, out.position[g], g, out.holder[g], touching_a,
                                        touching_b, &player, &capsule);
    if (depth > out.max_body_penetration_m) {
      out.max_body_penetration_m = depth;
      out.penetration_frame = g;
      out.penetration_where = problem.characters[player].id + " " +
                              bodies.model.CapsuleName(capsule) + " at frame " + std::to_string(g);
    }
  }
  return out;
}

}  // namespace mogra
