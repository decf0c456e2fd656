// LoadClipLibrary: confirmed terminal clips → one character skeleton, resampled, contiguous.
//
// Three ways a clip reaches the character (decided once per source skeleton):
//  - same topology (same joint names and parents): rotations copied channel by channel (through
//    quaternions when a joint's rotation order differs), root translation × leg ratio, other
//    position channels set to the character's offsets (its bone lengths);
//  - a joint map whose rest pose matches the character's (every joint mapped, parents mapped to
//    parents, every bone within 15° of the character's bone): the same rotation copy, by name;
//  - any other joint map: bone-direction retargeting. Per frame, the source's global joint
//    positions give, for each mapped character joint, the direction to its next mapped joint
//    down the hierarchy; the character joint is swung (shortest arc, from its parent's frame)
//    to point its bone the same way. Branch joints (pelvis, chest: three mapped branches) get
//    a full frame from the lateral line (hips, shoulders) and the up branch. This compensates
//    any rest-pose difference; twist about a bone axis is not transferred (hands and feet take
//    their forearm's and shin's roll), unmapped character joints keep their rest rotation.
#include "synth/clip_library.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include "body/body_joints.h"
#include "body/joint_maps.h"
#include "core/euler.h"
#include "core/fk.h"
#include "core/skeleton_tree.h"
#include "db/clips.h"

namespace mogra {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool SameTopology(const Skeleton& a, const Skeleton& b) {
  if (a.joint_count() != b.joint_count()) return false;
  for (uint32_t j = 0; j < a.joint_count(); ++j) {
    if (a.name(j) != b.name(j) || a.parent(j) != b.parent(j)) return false;
  }
  return true;
}

// Hip-to-ankle length along the bones (offset lengths, so the rest posture does not matter),
// the mean of both legs; 0 when the legs are not found.
double LegLength(const Skeleton& skeleton) {
  auto feet = FindFootJoints(skeleton);
  if (!feet.ok()) return 0.0;
  double total = 0.0;
  int legs = 0;
  for (const LegJoints* leg : {&feet->left, &feet->right}) {
    if (leg->hip < 0 || leg->foot < 0) continue;
    double length = 0.0;
    int32_t j = leg->foot;
    while (j >= 0 && j != leg->hip) {
      length += glm::length(glm::dvec3(skeleton.offset(static_cast<uint32_t>(j))));
      j = skeleton.parent(static_cast<uint32_t>(j));
    }
    if (j != leg->hip) continue;
    total += length;
    ++legs;
  }
  return legs ? total / legs : 0.0;
}

// Shortest-arc rotation taking unit vector a to unit vector b.
glm::dquat Arc(const glm::dvec3& a, const glm::dvec3& b) {
  const double d = glm::dot(a, b);
  if (d > 1.0 - 1e-12) return glm::dquat(1, 0, 0, 0);
  if (d < -1.0 + 1e-12) {
    glm::dvec3 axis = glm::cross(a, glm::dvec3(1, 0, 0));
    if (glm::length(axis) < 1e-6) axis = glm::cross(a, glm::dvec3(0, 1, 0));
    return glm::angleAxis(kPi, glm::normalize(axis));
  }
  const glm::dvec3 c = glm::cross(a, b);
  return glm::normalize(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

// Orthonormal frame (columns: lateral, up, their cross) from a lateral and an up vector.
glm::dmat3 Frame(const glm::dvec3& lateral, const glm::dvec3& up) {
  const glm::dvec3 l = glm::normalize(lateral);
  glm::dvec3 u = up - l * glm::dot(up, l);
  u = glm::length(u) < 1e-9 ? glm::dvec3(0, 1, 0) : glm::normalize(u);
  return glm::dmat3(l, u, glm::cross(l, u));
}

enum class Solve : uint8_t { kRest, kAim, kFrame };

struct JointSolve {
  Solve solve = Solve::kRest;
  uint32_t target = 0;                    // kAim: the character joint the bone points at
  uint32_t lat_a = 0, lat_b = 0, up = 0;  // kFrame: lateral pair (a → b) and up branch
  glm::dvec3 rest_aim{0.0};               // kAim: rest vector joint → target
  glm::dmat3 rest_frame{1.0};             // kFrame: the rest frame
};

// How one source skeleton becomes the character.
struct Plan {
  enum Kind { kCopy, kAimMap, kExcluded } kind = kExcluded;
  std::string reason;              // kExcluded
  double ratio = 1.0;              // character leg / source leg
  int32_t source_root = -1;        // source joint whose position drives the character root
  std::vector<int32_t> source_of;  // per character joint: source joint or -1
  std::vector<JointSolve> solves;  // kAimMap
  bool same_channels = false;      // kCopy: identical channel layout (plain copy of rotations)
  std::string note;
};

// The first mapped joint on the way down from `joint` through child `child` whose rest
// position is at least 5 cm from `joint` (else the deepest mapped one, else -1).
int32_t BranchEnd(const JointChildren& children, const std::vector<glm::dvec3>& rest,
                  const std::vector<int32_t>& source_of, uint32_t joint, uint32_t child) {
  int32_t found = -1;
  uint32_t j = child;
  while (true) {
    if (source_of[j] >= 0) {
      found = static_cast<int32_t>(j);
      if (glm::length(rest[j] - rest[joint]) >= 0.05) return found;
    }
    // Follow the child that leads to a mapped joint (the first such child).
    int32_t next = -1;
    for (uint32_t c : children.of(j)) {
      std::vector<uint32_t> stack{c};
      bool mapped = false;
      while (!stack.empty() && !mapped) {
        const uint32_t x = stack.back();
        stack.pop_back();
        if (source_of[x] >= 0) mapped = true;
        for (uint32_t y : children.of(x)) stack.push_back(y);
      }
      if (mapped) {
        next = static_cast<int32_t>(c);
        break;
      }
    }
    if (next < 0) return found;
    j = static_cast<uint32_t>(next);
  }
}

void PlanAim(const Skeleton& character, Plan& plan) {
  const uint32_t n = character.joint_count();
  const JointChildren children(character);
  const std::vector<glm::dvec3> rest = RestPositions<double>(character);
  plan.solves.assign(n, {});
  for (uint32_t j = 0; j < n; ++j) {
    if (plan.source_of[j] < 0) continue;
    std::vector<uint32_t> ends;
    for (uint32_t c : children.of(j)) {
      const int32_t e = BranchEnd(children, rest, plan.source_of, j, c);
      if (e >= 0) ends.push_back(static_cast<uint32_t>(e));
    }
    JointSolve& s = plan.solves[j];
    if (ends.size() >= 3) {
      double best = -1;
      for (size_t a = 0; a < ends.size(); ++a) {
        for (size_t b = a + 1; b < ends.size(); ++b) {
          const double d = glm::length(rest[ends[a]] - rest[ends[b]]);
          if (d > best) best = d, s.lat_a = ends[a], s.lat_b = ends[b];
        }
      }
      for (uint32_t e : ends) {
        if (e != s.lat_a && e != s.lat_b) {
          s.up = e;
          break;
        }
      }
      s.solve = Solve::kFrame;
      s.rest_frame = Frame(rest[s.lat_b] - rest[s.lat_a], rest[s.up] - rest[j]);
    } else if (!ends.empty() && glm::length(rest[ends[0]] - rest[j]) > 1e-6) {
      s.solve = Solve::kAim;
      s.target = ends[0];
      s.rest_aim = glm::normalize(rest[ends[0]] - rest[j]);
    }
  }
}

// A joint map whose rest pose matches: every character joint mapped, parents to parents, bones
// pointing the same way (within 15°).
bool RestPoseMatches(const Skeleton& character, const Skeleton& source,
                     const std::vector<int32_t>& source_of) {
  for (uint32_t j = 0; j < character.joint_count(); ++j) {
    if (source_of[j] < 0) return false;
    const int32_t p = character.parent(j);
    const int32_t sp = source.parent(static_cast<uint32_t>(source_of[j]));
    if ((p < 0) != (sp < 0)) return false;
    if (p >= 0 && source_of[static_cast<uint32_t>(p)] != sp) return false;
    const glm::dvec3 a(character.offset(j)), b(source.offset(static_cast<uint32_t>(source_of[j])));
    if (glm::length(a) < 1e-6 && glm::length(b) < 1e-6) continue;
    if (glm::length(a) < 1e-6 || glm::length(b) < 1e-6) return false;
    if (glm::dot(glm::normalize(a), glm::normalize(b)) < std::cos(15.0 * kPi / 180.0)) return false;
  }
  return true;
}

std::string Fixed(double v, int digits = 3) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

Plan MakePlan(const Skeleton& character, double character_leg, const Skeleton& source,
              const TakeRecord& take, const std::vector<JointMap>& maps, bool use_dialects) {
  Plan plan;
  const double leg = LegLength(source);
  if (leg <= 0.0 || character_leg <= 0.0) {
    plan.reason =
        "no legs found in the skeleton of take " + take.name + ": the root cannot be scaled";
    return plan;
  }
  plan.ratio = character_leg / leg;
  auto feet = FindFootJoints(source);
  plan.source_root = feet.ok() ? feet->pelvis : 0;
  const std::string scale = "root translation × " + Fixed(plan.ratio) + " (leg " + Fixed(leg) +
                            " m → " + Fixed(character_leg) + " m)";
  if (SameTopology(character, source)) {
    plan.kind = Plan::kCopy;
    plan.source_of.resize(character.joint_count());
    plan.same_channels = true;
    for (uint32_t j = 0; j < character.joint_count(); ++j) {
      plan.source_of[j] = static_cast<int32_t>(j);
      const auto a = character.channel_types(j), b = source.channel_types(j);
      plan.same_channels = plan.same_channels && std::equal(a.begin(), a.end(), b.begin(), b.end());
    }
    plan.source_root = 0;
    plan.note = "same topology: rotations copied, " + scale;
    return plan;
  }
  // The options' maps first, then (use_builtin_joint_maps) the one between the source's and the
  // character's dialects.
  const std::optional<DialectMatch> dialect = JointNaming::Builtin().Identify(source);
  const std::string dialect_name =
      dialect ? "dialect:" + JointNaming::Builtin().dialects()[dialect->dialect].name : "";
  const JointMap* map = nullptr;
  for (const JointMap& m : maps) {
    const bool prefix = !m.source_skeleton.empty() && take.name.rfind(m.source_skeleton, 0) == 0;
    const bool id = m.source_skeleton == "skeleton:" + std::to_string(take.skeleton_id);
    const bool of_dialect = dialect && m.source_skeleton == dialect_name;
    if (!prefix && !id && !of_dialect) continue;
    bool usable = true;
    for (const auto& [from, to] : m.joints) {
      usable = usable && source.FindJoint(from) >= 0 && character.FindJoint(to) >= 0;
    }
    if (usable) {
      map = &m;
      break;
    }
  }
  const std::optional<JointMap> between =
      map || !use_dialects ? std::nullopt : JointMapBetween(source, character);
  if (between) map = &*between;
  if (!map) {
    plan.reason = "topology differs from the character (" + std::to_string(source.joint_count()) +
                  " joints, " + source.name(0) + " root) and no joint map applies to take " +
                  take.name;
    return plan;
  }
  plan.source_of.assign(character.joint_count(), -1);
  for (const auto& [from, to] : map->joints) {
    plan.source_of[static_cast<uint32_t>(character.FindJoint(to))] = source.FindJoint(from);
  }
  if (RestPoseMatches(character, source, plan.source_of)) {
    plan.kind = Plan::kCopy;
    plan.same_channels = false;
    plan.source_root = plan.source_of[0];
    plan.note = "joint map '" + map->source_skeleton +
                "' with the character's rest pose: rotations copied by name, " + scale;
    return plan;
  }
  if (plan.source_of[0] >= 0) plan.source_root = plan.source_of[0];
  plan.kind = Plan::kAimMap;
  PlanAim(character, plan);
  size_t mapped = 0;
  for (int32_t s : plan.source_of) mapped += s >= 0;
  plan.note =
      "joint map '" + map->source_skeleton + "' (" + std::to_string(mapped) + " of " +
      std::to_string(character.joint_count()) +
      " character joints mapped), rest poses differ: bone directions retargeted (no twist), " +
      scale;
  return plan;
}

// Scratch buffers for one clip's conversion, sized once per source skeleton.
struct Scratch {
  std::vector<glm::vec3> positions;
  std::vector<glm::quat> rotations;
  std::vector<glm::dquat> global;  // character joints
  std::vector<float> previous;     // the previous output frame (angle continuity)
};

// Keeps each rotation channel within 180° of the previous frame's value.
void ConvertFrame(const Skeleton& character, const Skeleton& source, const Plan& plan,
                  std::span<const float> in, std::span<float> out, Scratch& scratch) {
  const uint32_t n = character.joint_count();
  std::fill(out.begin(), out.end(), 0.0f);
  // Non-root position channels: the character's own bone lengths.
  for (uint32_t j = 1; j < n; ++j) {
    const JointChannels& c = character.channels(j);
    for (int a = 0; a < 3; ++a) {
      if (c.position[a] >= 0) out[c.first + c.position[a]] = character.offset(j)[a];
    }
  }
  if (plan.kind == Plan::kCopy) {
    if (plan.same_channels) {
      for (uint32_t c = 0; c < character.channel_count(); ++c) {
        if (!IsPosition(character.ChannelTypeAt(c))) out[c] = in[c];
      }
    } else {
      for (uint32_t j = 0; j < n; ++j) {
        const uint32_t sj = static_cast<uint32_t>(plan.source_of[j]);
        SetLocalRotation(character, j, glm::dquat(LocalRotation(source, sj, in)), out);
      }
    }
    const glm::vec3 root = LocalTranslation(source, static_cast<uint32_t>(plan.source_root), in);
    const JointChannels& c = character.channels(0);
    for (int a = 0; a < 3; ++a) {
      if (c.position[a] >= 0)
        out[c.first + c.position[a]] = static_cast<float>(root[a] * plan.ratio);
    }
    return;
  }
  ComputeGlobalPose(source, in, scratch.positions, scratch.rotations);
  auto position_of = [&](uint32_t character_joint) {
    return glm::dvec3(scratch.positions[static_cast<uint32_t>(plan.source_of[character_joint])]);
  };
  for (uint32_t j = 0; j < n; ++j) {
    const int32_t p = character.parent(j);
    const glm::dquat parent =
        p < 0 ? glm::dquat(1, 0, 0, 0) : scratch.global[static_cast<uint32_t>(p)];
    const JointSolve& s = plan.solves[j];
    glm::dquat g = parent;
    if (s.solve == Solve::kAim) {
      const glm::dvec3 d = position_of(s.target) - position_of(j);
      if (glm::length(d) > 1e-6) g = Arc(parent * s.rest_aim, glm::normalize(d)) * parent;
    } else if (s.solve == Solve::kFrame) {
      const glm::dvec3 lat = position_of(s.lat_b) - position_of(s.lat_a),
                       up = position_of(s.up) - position_of(j);
      if (glm::length(lat) > 1e-6) {
        g = glm::normalize(glm::quat_cast(Frame(lat, up) * glm::transpose(s.rest_frame)));
      }
    }
    scratch.global[j] = g;
    SetLocalRotation(character, j, glm::inverse(parent) * g, out);
  }
  const glm::dvec3 root(scratch.positions[static_cast<uint32_t>(plan.source_root)]);
  const JointChannels& c = character.channels(0);
  for (int a = 0; a < 3; ++a) {
    if (c.position[a] >= 0) out[c.first + c.position[a]] = static_cast<float>(root[a] * plan.ratio);
  }
}

uint32_t ResampledFrames(uint32_t frames, double source_time, double target_time) {
  if (frames == 0) return 0;
  return static_cast<uint32_t>(std::floor((frames - 1) * source_time / target_time + 1e-6)) + 1;
}

uint32_t SourceFrame(uint32_t out_frame, double source_time, double target_time, uint32_t frames) {
  const double f = std::round(out_frame * target_time / source_time + 1e-6);
  return std::min(frames - 1, static_cast<uint32_t>(std::max(0.0, f)));
}

}  // namespace

Result<ClipLibrary> LoadClipLibrary(Library& library, const Grammar& grammar,
                                    const ClipLibraryOptions& options) {
  if (!(options.frame_rate > 0.0)) {
    return MakeError(ErrorCode::kInvalidInput, "clip library: frame_rate must be positive");
  }
  auto takes = library.ListTakes();
  if (!takes.ok()) return takes.error();
  std::map<int64_t, const TakeRecord*> take_of;
  for (const TakeRecord& t : *takes) take_of[t.id] = &t;

  ClipStore store(library, "clip-library");
  ClipQuery query;
  query.status = kConfirmed;
  auto found = store.Find(query);
  if (!found.ok()) return found.error();
  std::vector<Clip> clips;
  size_t not_terminal = 0;
  for (Clip& c : *found) {
    const SymbolId s = grammar.find_symbol(c.symbol);
    if (s == kNoSymbol || !grammar.is_terminal(s) || !take_of.count(c.take_id)) {
      ++not_terminal;
      continue;
    }
    clips.push_back(std::move(c));
  }
  if (clips.empty()) {
    return MakeError(ErrorCode::kNotFound,
                     "clip library: the database has no confirmed clip of a terminal of grammar '" +
                         grammar.name() + "'");
  }

  // The character.
  const TakeRecord* character_take = nullptr;
  if (!options.character_take.empty()) {
    const auto id = ParseTakeRef(options.character_take);
    for (const TakeRecord& t : *takes) {
      if ((id && t.id == *id) || t.name == options.character_take) character_take = &t;
    }
    if (!character_take) {
      return MakeError(ErrorCode::kNotFound,
                       "clip library: character take '" + options.character_take + "' not found");
    }
  } else {
    // The skeleton whose clips cover the most terminals (then: most clips, then the lowest id).
    std::map<int64_t, std::pair<std::vector<bool>, size_t>> cover;
    for (const Clip& c : clips) {
      auto& [terminals, count] = cover[take_of[c.take_id]->skeleton_id];
      terminals.resize(grammar.terminal_count());
      terminals[grammar.find_symbol(c.symbol)] = true;
      ++count;
    }
    int64_t best = 0;
    std::pair<size_t, size_t> best_score{0, 0};
    for (const auto& [skeleton, value] : cover) {
      const std::pair<size_t, size_t> score{
          static_cast<size_t>(std::count(value.first.begin(), value.first.end(), true)),
          value.second};
      if (score > best_score) best_score = score, best = skeleton;
    }
    for (const Clip& c : clips) {
      if (take_of[c.take_id]->skeleton_id == best) {
        character_take = take_of[c.take_id];
        break;
      }
    }
  }
  auto character = library.LoadSkeleton(character_take->skeleton_id);
  if (!character.ok()) return character.error();

  ClipLibrary out;
  out.character = std::move(*character);
  out.frame_time = 1.0 / options.frame_rate;
  out.clips_of_symbol.assign(grammar.terminal_count(), {});
  const double character_leg = LegLength(out.character);
  out.notes.push_back("character: skeleton of take " + character_take->name + " (" +
                      std::to_string(out.character.joint_count()) + " joints, leg " +
                      Fixed(character_leg) + " m), " + Fixed(options.frame_rate, 1) + " fps");
  if (not_terminal) {
    out.notes.push_back(std::to_string(not_terminal) +
                        " confirmed clip(s) skipped: symbol not a terminal of the grammar");
  }

  // Plans per source skeleton, and the output size, before any pose is written.
  struct SourceSkeleton {
    Skeleton skeleton;
    Plan plan;
    std::vector<std::string> takes;
  };
  std::map<int64_t, SourceSkeleton> sources;
  std::vector<uint32_t> out_frames(clips.size(), 0);
  size_t total = 0;
  for (size_t i = 0; i < clips.size(); ++i) {
    const TakeRecord& take = *take_of[clips[i].take_id];
    auto it = sources.find(take.skeleton_id);
    if (it == sources.end()) {
      auto skeleton = library.LoadSkeleton(take.skeleton_id);
      if (!skeleton.ok()) return skeleton.error();
      SourceSkeleton s;
      s.plan = MakePlan(out.character, character_leg, *skeleton, take, options.joint_maps,
                        options.use_builtin_joint_maps);
      s.skeleton = std::move(*skeleton);
      it = sources.emplace(take.skeleton_id, std::move(s)).first;
    }
    if (std::find(it->second.takes.begin(), it->second.takes.end(), take.name) ==
        it->second.takes.end()) {
      it->second.takes.push_back(take.name);
    }
    if (it->second.plan.kind == Plan::kExcluded) {
      out.excluded.emplace_back(clips[i].id, clips[i].symbol + ": " + it->second.plan.reason);
      continue;
    }
    out_frames[i] = ResampledFrames(clips[i].frames(), take.frame_time, out.frame_time);
    total += out_frames[i];
  }
  for (const auto& [id, s] : sources) {
    std::string names;
    for (size_t k = 0; k < s.takes.size() && k < 4; ++k) names += (k ? ", " : "") + s.takes[k];
    if (s.takes.size() > 4) names += ", … (" + std::to_string(s.takes.size()) + " takes)";
    out.notes.push_back(
        "skeleton:" + std::to_string(id) + " [" + names +
        "]: " + (s.plan.kind == Plan::kExcluded ? "excluded: " + s.plan.reason : s.plan.note));
  }

  const uint32_t channels = out.character.channel_count();
  out.channels.resize(total * channels);
  Scratch scratch;
  scratch.global.resize(out.character.joint_count());
  size_t offset = 0;
  for (size_t i = 0; i < clips.size(); ++i) {
    if (out_frames[i] == 0) continue;
    const Clip& clip = clips[i];
    const TakeRecord& take = *take_of[clip.take_id];
    const SourceSkeleton& source = sources[take.skeleton_id];
    auto loaded = library.LoadTake(clip.take_id, clip.first, clip.end);
    if (!loaded.ok()) return loaded.error();
    const Motion& motion = loaded->motion;
    if (motion.frame_count() != clip.frames() || !SameTopology(loaded->skeleton, source.skeleton)) {
      return MakeError(ErrorCode::kCorrupt,
                       "clip library: clip:" + std::to_string(clip.id) +
                           " does not match its take's stored frames or skeleton");
    }
    scratch.positions.resize(source.skeleton.joint_count());
    scratch.rotations.resize(source.skeleton.joint_count());
    LibraryClip lc;
    lc.clip_id = clip.id;
    lc.take_id = clip.take_id;
    lc.take_first = clip.first;
    lc.symbol = grammar.find_symbol(clip.symbol);
    lc.symbol_name = clip.symbol;
    lc.frames = out_frames[i];
    lc.pose_offset = offset;
    for (uint32_t f = 0; f < lc.frames; ++f) {
      const uint32_t sf = SourceFrame(f, take.frame_time, out.frame_time, motion.frame_count());
      std::span<float> dst(out.channels.data() + offset + static_cast<size_t>(f) * channels,
                           channels);
      ConvertFrame(out.character, source.skeleton, source.plan, motion.frame(sf), dst, scratch);
      if (f > 0) UnwrapEulerChannels(out.character, dst, {dst.data() - channels, channels});
    }
    auto events = store.EventsOf(clip.take_id, clip.first, clip.end);
    if (!events.ok()) return events.error();
    for (const Event& e : *events) {
      // Nearest output frame; a tie (a 120 fps event between two 30 fps frames) goes to the
      // later one, even when the file's rounded frame time puts it a hair below the half.
      const double t = (e.frame - clip.first) * take.frame_time / out.frame_time;
      const uint32_t f =
          std::min(lc.frames - 1, static_cast<uint32_t>(std::max(0.0, std::round(t + 1e-3))));
      lc.events.push_back({e.kind, f});
    }
    offset += static_cast<size_t>(lc.frames) * channels;
    out.clips_of_symbol[lc.symbol].push_back(static_cast<uint32_t>(out.clips.size()));
    out.clips.push_back(std::move(lc));
  }
  if (out.clips.empty()) {
    return MakeError(ErrorCode::kNotFound, "clip library: every confirmed clip was excluded (" +
                                               out.excluded.front().second + ")");
  }
  AddMirroredVariants(options, out);
  AddBorrowedClips(options, out, grammar);
  AddTrimmedVariants(options, out);
  return out;
}

void UnwrapEulerChannels(const Skeleton& character, std::span<float> frame,
                         std::span<const float> previous) {
  for (uint32_t c = 0; c < character.channel_count(); ++c) {
    if (IsPosition(character.ChannelTypeAt(c))) continue;
    float v = frame[c];
    while (v - previous[c] > 180.0f) v -= 360.0f;
    while (v - previous[c] < -180.0f) v += 360.0f;
    frame[c] = v;
  }
}

}  // namespace mogra
