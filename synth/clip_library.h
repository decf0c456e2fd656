// The motion a character can be made of (issue 6): every confirmed clip of a grammar terminal
// in the database, mapped onto one character skeleton, with its events, as local poses in one
// contiguous array. The sampler splices these clips; it never reads the database itself.
//
// Same-topology clips (same joint names and parents as the character) are retargeted by copying
// joint rotations and scaling the root translation by the ratio of leg lengths; other
// topologies go through an explicit joint map (ClipLibraryOptions::joint_maps) or are excluded
// and listed in `excluded` with the reason.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/result.h"
#include "core/skeleton.h"
#include "db/library.h"
#include "grammars/grammar.h"

namespace mogra {

struct LibraryEvent {
  std::string kind;    // "release", "catch", "contact_left", …
  uint32_t frame = 0;  // frame inside the clip (0 = its first frame)
};

struct LibraryClip {
  int64_t clip_id = 0;
  int64_t take_id = 0;
  uint32_t take_first = 0;  // the clip's first frame in its take
  SymbolId symbol = kNoSymbol;  // a terminal of the grammar
  std::string symbol_name;
  uint32_t frames = 0;
  size_t pose_offset = 0;  // into ClipLibrary::channels: frames × character.channel_count()
  std::vector<LibraryEvent> events;
  int32_t index_row = -1;  // the clip's row in the transition index, when there is one
};

struct ClipLibrary {
  Skeleton character;     // every clip's channels follow this skeleton's column layout
  double frame_time = 0;  // seconds per frame, shared by every clip (resampled on load)
  std::vector<LibraryClip> clips;
  std::vector<float> channels;  // all clips' frames, contiguous (Motion's layout per clip)
  // clips_of_symbol[terminal] = indices into clips; terminals without clips have none.
  std::vector<std::vector<uint32_t>> clips_of_symbol;
  std::vector<std::pair<int64_t, std::string>> excluded;  // clip id, why
  std::vector<std::string> notes;  // retargeting decisions, for the report

  std::span<const float> frame(const LibraryClip& clip, uint32_t f) const {
    const size_t n = character.channel_count();
    return {channels.data() + clip.pose_offset + f * n, n};
  }
};

struct JointMap {
  std::string source_skeleton;  // take name prefix or skeleton fingerprint it applies to
  std::vector<std::pair<std::string, std::string>> joints;  // source joint → character joint
};

struct ClipLibraryOptions {
  // The take whose skeleton becomes the character; empty = the skeleton of the first confirmed
  // clip of the rarest terminal (so that the scarce actions need no retargeting).
  std::string character_take;
  double frame_rate = 30.0;  // clips are resampled to this rate
  std::vector<JointMap> joint_maps;
};

// Loads every confirmed clip whose symbol is a terminal of `grammar`. Fails when the database
// has no such clip; terminals without clips are allowed here (the caller reports coverage).
Result<ClipLibrary> LoadClipLibrary(Library& library, const Grammar& grammar,
                                    const ClipLibraryOptions& options = {});

}  // namespace mogra
