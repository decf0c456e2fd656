// SynthesisWeights as JSON: `mogra synth --weights FILE` (and the synthesis bench) override any
// subset of the defaults (synth/scene.h, docs/synthesis.md), and report.json records the
// weights a scene was synthesised with.
//
//   { "position": 20, "synch": 2, "free_symbols": ["run", "walk", "idle", "guard"] }
//
// Keys are the SynthesisWeights member names. Numbers must be finite and not negative
// (collision_step a positive integer); an unknown key is an error, so a typo never passes
// silently.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "core/result.h"
#include "synth/scene.h"

namespace mogra {

// Reads `path` and overrides the weights it names; on error `weights` is unchanged and the
// message names the file and the key (or the JSON syntax error's line and column).
Status ReadSynthesisWeights(const std::string& path, SynthesisWeights& weights);
// The same from the file's text; `where` (the path) prefixes the messages.
Status ParseSynthesisWeights(std::string_view text, const std::string& where,
                             SynthesisWeights& weights);
// The same from a parsed document; `where` prefixes the messages.
Status ApplySynthesisWeights(const nlohmann::json& document, const std::string& where,
                             SynthesisWeights& weights);
nlohmann::json SynthesisWeightsJson(const SynthesisWeights& weights);

}  // namespace mogra
