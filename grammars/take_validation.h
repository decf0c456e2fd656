// Validating a performer's take against a grammar: the take's confirmed clips, in time order,
// are its action string; each clip must also carry what the grammar requires of its terminal
// (keyframe events inside its range, relations of the required kinds).
//
// Plain data in, plain data out: the caller (the CLI, the annotator) reads clips, events and
// relations from the database; this module knows nothing of storage.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "grammars/earley.h"
#include "grammars/grammar.h"

namespace mogra {

struct ActionClip {
  int64_t clip_id = 0;
  uint32_t first = 0, end = 0;  // take frames, end exclusive
  std::string symbol;
  std::vector<std::string> events;     // kinds of the events inside [first, end)
  std::vector<std::string> relations;  // kinds of the relations the clip takes part in
};

struct RequirementViolation {
  size_t clip_index = 0;  // into the validated clips
  std::string message;    // "clip:12 (frames 120-180) pass: no 'release' event"
};

struct TakeValidation {
  bool parses = false;
  Diagnostic diagnostic;
  // !parses: the clip at the diagnostic's position (clips.size() when the string is incomplete).
  size_t violating_clip = 0;
  std::string message;  // one line: "valid", or the violation with clip id and frames
  std::vector<RequirementViolation> requirements;
  bool valid() const { return parses && requirements.empty(); }
};

// `clips` must be in time order. `start` as for EarleyParser (kNoSymbol: any start symbol).
TakeValidation ValidateClips(EarleyParser& parser, std::span<const ActionClip> clips,
                             SymbolId start);

}  // namespace mogra
