// AddMirroredVariants and AddBorrowedClips (clip_library.h): more clips for terminals the
// corpus covers thinly, made from the clips it has.
#include <algorithm>
#include <string>

#include "core/euler.h"
#include "core/fk.h"
#include "synth/clip_library.h"

namespace mogra {
namespace {

// The name with its side swapped ("LeftArm" ↔ "RightArm", "LHipJoint" ↔ "RHipJoint",
// "hand_L" ↔ "hand_R"), or the name itself for a joint on the midline.
std::string SwapSide(const std::string& name) {
  auto swap_word = [&](const std::string& a, const std::string& b, std::string& out) {
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      const size_t at = name.find(from);
      if (at != std::string::npos) {
        out = name.substr(0, at) + to + name.substr(at + from.size());
        return true;
      }
    }
    return false;
  };
  std::string out;
  if (swap_word("Left", "Right", out) || swap_word("left", "right", out)) return out;
  if (name.size() >= 2 && (name[0] == 'L' || name[0] == 'R') &&
      std::isupper(static_cast<unsigned char>(name[1])))
    return std::string(1, name[0] == 'L' ? 'R' : 'L') + name.substr(1);
  for (const char* suffix : {"_L", ".L", "-L", "_R", ".R", "-R"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return name.substr(0, name.size() - 1) + (s.back() == 'L' ? "R" : "L");
  }
  return name;
}

glm::quat Reflect(const glm::quat& q) {  // across the plane x = 0
  return {q.w, q.x, -q.y, -q.z};
}

}  // namespace

void AddMirroredVariants(const ClipLibraryOptions& options, ClipLibrary& library) {
  if (options.mirror_symbols.empty()) return;
  const Skeleton& skeleton = library.character;
  const uint32_t joints = skeleton.joint_count(), channels = skeleton.channel_count();
  std::vector<uint32_t> partner(joints);
  for (uint32_t j = 0; j < joints; ++j) {
    const int32_t p = skeleton.FindJoint(SwapSide(skeleton.name(j)));
    partner[j] = p >= 0 ? static_cast<uint32_t>(p) : j;
  }
  std::vector<glm::quat> rotations(joints);
  const size_t full_clips = library.clips.size();
  std::string added;
  for (size_t i = 0; i < full_clips; ++i) {
    const LibraryClip original = library.clips[i];  // a copy: push_back below may reallocate
    if (original.trimmed_from >= 0 || original.mirrored || !original.borrowed_from.empty() ||
        std::find(options.mirror_symbols.begin(), options.mirror_symbols.end(),
                  original.symbol_name) == options.mirror_symbols.end()) {
      continue;
    }
    LibraryClip mirrored = original;
    mirrored.mirrored = true;
    mirrored.pose_offset = library.channels.size();
    library.channels.resize(library.channels.size() +
                            static_cast<size_t>(original.frames) * channels);
    for (uint32_t f = 0; f < original.frames; ++f) {
      const std::span<const float> source = library.frame(original, f);
      const std::span<float> target(
          library.channels.data() + mirrored.pose_offset + size_t{f} * channels, channels);
      std::copy(source.begin(), source.end(), target.begin());
      for (uint32_t j = 0; j < joints; ++j) rotations[j] = LocalRotation(skeleton, j, source);
      for (uint32_t j = 0; j < joints; ++j) {
        if (skeleton.channels(j).rotation_count == 0) continue;
        SetLocalRotation(skeleton, j, Reflect(rotations[partner[j]]), target);
      }
      glm::vec3 root = LocalTranslation(skeleton, 0, source);
      root.x = -root.x;
      SetLocalTranslation(skeleton, 0, root, target);
      if (f > 0) UnwrapEulerChannels(skeleton, target, {target.data() - channels, channels});
    }
    library.clips_of_symbol[mirrored.symbol].push_back(static_cast<uint32_t>(library.clips.size()));
    library.clips.push_back(std::move(mirrored));
    added += (added.empty() ? "" : ", ") + original.symbol_name +
             " clip:" + std::to_string(original.clip_id);
  }
  if (!added.empty()) library.notes.push_back("mirrored variants: " + added);
}

void AddBorrowedClips(const ClipLibraryOptions& options, ClipLibrary& library,
                      const Grammar& grammar) {
  for (const auto& [symbol, other] : options.borrow) {
    const SymbolId to = grammar.find_symbol(symbol), from = grammar.find_symbol(other);
    if (to == kNoSymbol || from == kNoSymbol || !grammar.is_terminal(to) ||
        !grammar.is_terminal(from) || to == from) {
      continue;
    }
    std::string added;
    const std::vector<uint32_t> pool = library.clips_of_symbol[from];
    for (uint32_t k : pool) {
      LibraryClip clip = library.clips[k];
      if (clip.trimmed_from >= 0 || !clip.borrowed_from.empty()) continue;
      clip.borrowed_from = clip.symbol_name;
      clip.symbol = to;
      clip.symbol_name = symbol;
      library.clips_of_symbol[to].push_back(static_cast<uint32_t>(library.clips.size()));
      library.clips.push_back(std::move(clip));
      if (!added.empty()) added += ", ";
      added += "clip:";
      added += std::to_string(library.clips.back().clip_id);
    }
    if (!added.empty()) {
      std::string note = symbol;
      note.append(" also plays the ").append(other).append(" clips ").append(added);
      library.notes.push_back(std::move(note));
    }
  }
}

}  // namespace mogra
