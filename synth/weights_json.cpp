#include "synth/weights_json.h"

#include <cmath>
#include <cstdio>
#include <iterator>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/json_nesting.h"

namespace mogra {
namespace {

struct FloatWeight {
  const char* name;
  float SynthesisWeights::*member;
  bool positive;  // divides a term (w1-w4) or a distance (ball_speed): 0 is not allowed
  double max = HUGE_VAL;
};

constexpr FloatWeight kFloatWeights[] = {
    {"w_user", &SynthesisWeights::w_user, true},
    {"w_smooth", &SynthesisWeights::w_smooth, true},
    {"w_collision", &SynthesisWeights::w_collision, true},
    {"w_effort", &SynthesisWeights::w_effort, true},
    {"position", &SynthesisWeights::position, false},
    {"direction", &SynthesisWeights::direction, false},
    {"distance", &SynthesisWeights::distance, false},
    {"line", &SynthesisWeights::line, false},
    {"synch", &SynthesisWeights::synch, false},
    {"ball_speed", &SynthesisWeights::ball_speed, true},
    {"steer_degrees", &SynthesisWeights::steer_degrees, false, 180.0},
    {"stride_warp", &SynthesisWeights::stride_warp, false, 0.5},
    {"extra_action", &SynthesisWeights::extra_action, false},
    {"extra_ball_action", &SynthesisWeights::extra_ball_action, false},
    {"tail", &SynthesisWeights::tail, false},
    {"defend_position", &SynthesisWeights::defend_position, false},
    {"defend_facing", &SynthesisWeights::defend_facing, false},
    {"defend_turn_degrees", &SynthesisWeights::defend_turn_degrees, false, 180.0},
};

std::string KnownKeys() {
  std::string keys;
  for (const FloatWeight& w : kFloatWeights) keys += std::string(keys.empty() ? "" : ", ") + w.name;
  return keys + ", collision_step, free_symbols, ball_symbols";
}

std::string FormatNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

Error BadValue(const std::string& where, const std::string& key, const char* expected,
               const nlohmann::json& found) {
  return MakeError(ErrorCode::kInvalidInput,
                   where + ": '" + key + "' must be " + expected + ", found " + found.dump());
}

Status ApplyOne(const std::string& where, const std::string& key, const nlohmann::json& value,
                SynthesisWeights& weights) {
  for (const FloatWeight& w : kFloatWeights) {
    if (key != w.name) continue;
    if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0 ||
        (w.positive && value.get<double>() == 0) || value.get<double>() > w.max) {
      std::string expected = w.positive ? "a positive number" : "a number >= 0";
      if (w.max != HUGE_VAL) expected = "a number from 0 to " + FormatNumber(w.max);
      return BadValue(where, key, expected.c_str(), value);
    }
    weights.*w.member = value.get<float>();
    return Status::Ok();
  }
  if (key == "collision_step") {
    if (!value.is_number_integer() || value.get<int64_t>() < 1 || value.get<int64_t>() > 1000) {
      return BadValue(where, key, "an integer from 1 to 1000", value);
    }
    weights.collision_step = value.get<uint32_t>();
    return Status::Ok();
  }
  if (key == "free_symbols" || key == "ball_symbols") {
    if (!value.is_array()) return BadValue(where, key, "an array of terminal names", value);
    std::vector<std::string> symbols;
    for (const nlohmann::json& symbol : value) {
      if (!symbol.is_string()) return BadValue(where, key, "an array of terminal names", value);
      symbols.push_back(symbol.get<std::string>());
    }
    (key == "free_symbols" ? weights.free_symbols : weights.ball_symbols) = std::move(symbols);
    return Status::Ok();
  }
  return MakeError(ErrorCode::kInvalidInput,
                   where + ": unknown weight '" + key + "' (known: " + KnownKeys() + ")");
}

}  // namespace

Status ApplySynthesisWeights(const nlohmann::json& document, const std::string& where,
                             SynthesisWeights& weights) {
  if (!document.is_object()) {
    return MakeError(
        ErrorCode::kInvalidInput,
        where + ": expected a JSON object of weights, found " + std::string(document.type_name()));
  }
  SynthesisWeights updated = weights;
  for (auto it = document.begin(); it != document.end(); ++it) {
    if (Status s = ApplyOne(where, it.key(), it.value(), updated); !s) return s;
  }
  weights = std::move(updated);
  return Status::Ok();
}

Status ParseSynthesisWeights(std::string_view text, const std::string& where,
                             SynthesisWeights& weights) {
  MOGRA_TRY(CheckJsonNesting(text, where));
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    return MakeError(ErrorCode::kInvalidInput, where + ": not valid JSON: " + e.what());
  }
  return ApplySynthesisWeights(document, where, weights);
}

Status ReadSynthesisWeights(const std::string& path, SynthesisWeights& weights) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  return ParseSynthesisWeights(*text, path, weights);
}

nlohmann::json SynthesisWeightsJson(const SynthesisWeights& weights) {
  nlohmann::json out = nlohmann::json::object();
  for (const FloatWeight& w : kFloatWeights) out[w.name] = weights.*w.member;
  out["collision_step"] = weights.collision_step;
  out["free_symbols"] = weights.free_symbols;
  out["ball_symbols"] = weights.ball_symbols;
  return out;
}

}  // namespace mogra
