// Synthesis weights JSON (`mogra synth --weights`) on arbitrary text.
#include <nlohmann/json.hpp>

#include "fuzz/fuzz_targets.h"
#include "synth/weights_json.h"

namespace mogra::fuzz {

int Weights(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  SynthesisWeights weights;
  if (!ParseSynthesisWeights(text, "fuzz.json", weights).ok()) return 0;
  // What report.json records reads back as the same weights.
  const std::string written = SynthesisWeightsJson(weights).dump();
  SynthesisWeights again;
  Check(ParseSynthesisWeights(written, "written.json", again).ok(), "written weights read back");
  Check(SynthesisWeightsJson(again) == SynthesisWeightsJson(weights), "weights round-trip");
  return 0;
}

}  // namespace mogra::fuzz
