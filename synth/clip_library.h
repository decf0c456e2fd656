// The motion a character can be made of (issue 6): every confirmed clip of a grammar terminal
// in the database, mapped onto one character skeleton, with its events, as local poses in one
// contiguous array. The sampler splices these clips; it never reads the database itself.
//
// Same-topology clips (same joint names and parents as the character) are retargeted by copying
// joint rotations and scaling the root translation by the ratio of leg lengths; other
// topologies go through a joint map (ClipLibraryOptions::joint_maps, or the one between the
// skeletons' dialects) or are excluded and listed in `excluded` with the reason.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "body/joint_maps.h"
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
  uint32_t take_first = 0;      // the clip's first frame in its take
  SymbolId symbol = kNoSymbol;  // a terminal of the grammar
  std::string symbol_name;
  uint32_t frames = 0;
  size_t pose_offset = 0;  // into ClipLibrary::channels: frames × character.channel_count()
  std::vector<LibraryEvent> events;
  int32_t index_row = -1;  // the clip's row in the transition index, when there is one
  // A trimmed variant (AddTrimmedVariants): the library index of the full clip whose first
  // `frames` frames it plays, sharing its poses and its clip_id; -1 for a full clip.
  int32_t trimmed_from = -1;
  bool mirrored = false;  // AddMirroredVariants: left and right swapped (its own poses)
  // AddBorrowedClips: a clip of another terminal that this one also plays (sharing its poses
  // and clip_id); its name, else empty.
  std::string borrowed_from;
};

struct ClipLibrary {
  Skeleton character;     // every clip's channels follow this skeleton's column layout
  double frame_time = 0;  // seconds per frame, shared by every clip (resampled on load)
  std::vector<LibraryClip> clips;
  std::vector<float> channels;  // all clips' frames, contiguous (Motion's layout per clip)
  // clips_of_symbol[terminal] = indices into clips; terminals without clips have none.
  std::vector<std::vector<uint32_t>> clips_of_symbol;
  std::vector<std::pair<int64_t, std::string>> excluded;  // clip id, why
  std::vector<std::string> notes;                         // retargeting decisions, for the report

  std::span<const float> frame(const LibraryClip& clip, uint32_t f) const {
    const size_t n = character.channel_count();
    return {channels.data() + clip.pose_offset + f * n, n};
  }
};

// The character of `mogra synth`, the tactics board and Python's synthesize unless told: CMU
// subject 6's basketball take, whose skeleton carries most of the curated library's terminals
// (scripts/build-library.sh).
inline constexpr const char* kDefaultCharacterTake = "06_14";

struct ClipLibraryOptions {
  // The take ("take:12" or a name) whose skeleton becomes the character; empty = the skeleton
  // whose confirmed clips cover the most terminals (ties: the most clips), so that most actions
  // need no retargeting. (The rarest terminal's skeleton was the first idea; in the curated
  // basketball library that is a Bandai gesture take, which would make every basketball clip a
  // retarget onto a 22-joint body.)
  std::string character_take;
  double frame_rate = 30.0;  // clips are resampled to this rate (nearest source frame)
  // Tried in order, before the built-in maps. A map (body/joint_maps.h) applies to takes whose
  // name starts with source_skeleton, to "skeleton:<id>" or to "dialect:<name>", when all its
  // joints exist on both sides; its targets are character joints.
  std::vector<JointMap> joint_maps;
  // Then map a source of a known dialect onto the character's dialect part by part
  // (JointMapBetween, body/dialects.h): Bandai Namco dataset 1 and CMU-3dsMax onto CMU in the
  // curated library, and Biovision, Mixamo, Unreal, Daz Genesis and Biped skeletons.
  bool use_builtin_joint_maps = true;
  // Waiting actions that may last less than their clip (AddTrimmedVariants): a player who must
  // catch a pass on time waits for as long as it takes, which whole clips of 0.6-0.7 s cannot
  // time to the 2 frames a synch allows.
  std::vector<std::string> trim_symbols = {"idle", "hold", "guard"};
  uint32_t trim_min_frames = 6;   // shortest variant (0.2 s at 30 fps)
  uint32_t trim_step_frames = 2;  // variant lengths: min, min + step, … below the clip's own
  // Terminals whose clips are also played mirrored (left and right swapped, AddMirroredVariants):
  // the corpus's only defensive shuffle moves to the defender's right; mirrored, it also moves
  // to the left.
  std::vector<std::string> mirror_symbols = {"guard"};
  // (terminal, other terminal): the first also plays the second's clips (AddBorrowedClips). A
  // defender waits in front of its mark with guard, the grammar's only waiting move for
  // defence, and the corpus has no captured defensive stance: standing (idle) stands in.
  std::vector<std::pair<std::string, std::string>> borrow = {{"guard", "idle"}};
};

// Adds, for every event-free clip of a trim symbol, its prefixes of trim_min_frames,
// trim_min_frames + trim_step_frames, … frames (below its own length) as clips of the same
// symbol: they share its poses (no copy), its clip_id and so its transition-index row (the seam
// cost of a prefix is taken as the full clip's: standing still ends in the pose it passes
// through). LoadClipLibrary calls it; it appends a note saying what it added.
void AddTrimmedVariants(const ClipLibraryOptions& options, ClipLibrary& library);

// Adds, for every full clip of a mirror symbol, its mirror image across the character's
// sagittal plane: each joint takes the rotation of its left/right partner (names with Left/Right,
// L/R, _L/_R swapped) reflected (quaternion (w, x, y, z) → (w, x, −y, −z)), the root's
// translation x negated; events are kept. Its own poses, the clip_id (and so the index row) of
// the original. Appends a note.
void AddMirroredVariants(const ClipLibraryOptions& options, ClipLibrary& library);

// Adds, for every (terminal, other) pair of options.borrow, the other terminal's full clips as
// clips of the terminal (same poses, clip_id and events). Appends a note.
void AddBorrowedClips(const ClipLibraryOptions& options, ClipLibrary& library,
                      const Grammar& grammar);

// Moves each Euler channel of `frame` by whole turns to within 180° of `previous`, so that
// channels stay continuous from frame to frame.
void UnwrapEulerChannels(const Skeleton& character, std::span<float> frame,
                         std::span<const float> previous);

// Loads every confirmed clip whose symbol is a terminal of `grammar`. Fails when the database
// has no such clip; terminals without clips are allowed here (the caller reports coverage).
Result<ClipLibrary> LoadClipLibrary(Library& library, const Grammar& grammar,
                                    const ClipLibraryOptions& options = {});

}  // namespace mogra
