// A synthesised character's action string as JSON: one codec for the glTF extras of scene.glb
// (mogra synth, mogra export) and the tactics board's API, in the vocabulary of docs/json.md
// (references are "clip:N"/"take:N" strings).
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

namespace mogra {

class Grammar;
struct SynthesisOutcome;

// [{symbol, clip: "clip:N", take: "take:N", take_first (the clip's first frame in its take),
//   start_frame (scene frames), frames, start_time (s), events: [{kind, frame, time}]}]
// for character c of outcome (c < outcome.result.best.characters.size()).
nlohmann::json ActionsJson(const Grammar& grammar, const SynthesisOutcome& outcome, uint32_t c);

}  // namespace mogra
