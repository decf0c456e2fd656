// Request parsing for the annotator's API: HTTP errors, JSON body fields with 400s that name the
// field, integers in paths and queries. Internal to annotate/server.
#pragma once

#include <charconv>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "core/json_nesting.h"
#include "core/result.h"
#include "db/records_json.h"

namespace mogra::annotate_http {

using json = nlohmann::json;

// A request that cannot be served: HTTP status and message (plus an optional body to merge).
struct HttpError {
  int status = 400;
  std::string message;
  json extra = json::object();
};

inline HttpError FromError(const Error& error) {
  switch (error.code) {
    case ErrorCode::kInvalidInput:
    case ErrorCode::kUnsupported:
      return {400, error.message};
    case ErrorCode::kNotFound:
      return {404, error.message};
    case ErrorCode::kConflict:
    case ErrorCode::kAlreadyExists:  // a duplicate event or relation
      return {409, error.message};
    default:
      return {500, error.message};
  }
}

// Body fields, with 400s that name the field.
class Body {
 public:
  static std::variant<Body, HttpError> Parse(const std::string& text) {
    // Deeper than any request needs: refused before parsing (core/json_nesting.h).
    if (Status nesting = CheckJsonNesting(text, "request body"); !nesting.ok())
      return HttpError{400, nesting.error().message};
    json value = json::parse(text, nullptr, false);
    if (value.is_discarded()) return HttpError{400, "request body is not valid JSON"};
    if (!value.is_object()) return HttpError{400, "request body must be a JSON object"};
    return Body(std::move(value));
  }
  bool has(const char* key) const { return value_.contains(key) && !value_[key].is_null(); }
  // The raw value of a field that has() says is there, for shapes no helper below reads.
  const json& field(const char* key) const { return value_.at(key); }
  std::optional<HttpError> Int(const char* key, int64_t& out, int64_t min, int64_t max,
                               bool required) const {
    if (!has(key)) {
      if (required) return HttpError{400, std::string("missing field '") + key + "'"};
      return std::nullopt;
    }
    const json& v = value_[key];
    if (!v.is_number_integer())
      return HttpError{400, std::string("field '") + key + "' must be an integer"};
    out = v.get<int64_t>();
    if (out < min || out > max) {
      return HttpError{400, std::string("field '") + key + "' out of range [" +
                                std::to_string(min) + ", " + std::to_string(max) + "]"};
    }
    return std::nullopt;
  }
  // A reference to a record of `kind`: "clip:12" (as every response writes it) or 12.
  std::optional<HttpError> Ref(const char* key, std::string_view kind, int64_t& out,
                               bool required) const {
    if (!has(key)) {
      if (required) return HttpError{400, std::string("missing field '") + key + "'"};
      return std::nullopt;
    }
    auto id = RefFromJson(value_[key], kind);
    if (!id) {
      return HttpError{400, std::string("field '") + key + "' must be a " + std::string(kind) +
                                " reference (\"" + std::string(kind) + ":N\" or N)"};
    }
    out = *id;
    return std::nullopt;
  }
  std::optional<HttpError> String(const char* key, std::string& out, bool required) const {
    if (!has(key)) {
      if (required) return HttpError{400, std::string("missing field '") + key + "'"};
      return std::nullopt;
    }
    const json& v = value_[key];
    if (!v.is_string()) return HttpError{400, std::string("field '") + key + "' must be a string"};
    out = v.get<std::string>();
    if (required && out.empty())
      return HttpError{400, std::string("field '") + key + "' must not be empty"};
    if (out.size() > 200)
      return HttpError{400, std::string("field '") + key + "' is longer than 200 characters"};
    return std::nullopt;
  }
  std::optional<HttpError> Bool(const char* key, bool& out) const {
    if (!has(key)) return std::nullopt;
    if (!value_[key].is_boolean())
      return HttpError{400, std::string("field '") + key + "' must be true or false"};
    out = value_[key].get<bool>();
    return std::nullopt;
  }
  std::optional<HttpError> Number(const char* key, std::optional<double>& out, double min,
                                  double max) const {
    if (!has(key)) return std::nullopt;
    if (!value_[key].is_number())
      return HttpError{400, std::string("field '") + key + "' must be a number"};
    double v = value_[key].get<double>();
    if (!(v >= min && v <= max))
      return HttpError{400, std::string("field '") + key + "' out of range"};
    out = v;
    return std::nullopt;
  }

  // A required, non-empty array of {id, row_version} objects (at most 10,000); errors name the
  // element as a JSON pointer (/clips/3/row_version).
  std::optional<HttpError> IdVersions(const char* key,
                                      std::vector<std::pair<int64_t, int64_t>>& out) const {
    if (!has(key)) return HttpError{400, std::string("missing field '") + key + "'"};
    const json& items = value_[key];
    if (!items.is_array() || items.empty() || items.size() > 10000) {
      return HttpError{400, std::string("field '") + key +
                                "' must be an array of 1 to 10000 {id, row_version} objects"};
    }
    for (size_t i = 0; i < items.size(); ++i) {
      const std::string at = "/" + std::string(key) + "/" + std::to_string(i);
      const json& item = items[i];
      if (!item.is_object()) return HttpError{400, at + " must be an object {id, row_version}"};
      int64_t ids[2] = {0, 0};
      const char* names[2] = {"id", "row_version"};
      for (int k = 0; k < 2; ++k) {
        if (!item.contains(names[k]) || !item[names[k]].is_number_integer() ||
            item[names[k]].get<int64_t>() < 1) {
          return HttpError{400, at + "/" + names[k] + " must be a positive integer"};
        }
        ids[k] = item[names[k]].get<int64_t>();
      }
      out.emplace_back(ids[0], ids[1]);
    }
    return std::nullopt;
  }

 private:
  explicit Body(json value) : value_(std::move(value)) {}
  json value_;
};

inline std::optional<int64_t> ParseInt(std::string_view text) {
  int64_t value = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

inline constexpr int64_t kMaxFrame = 0x7fffffff;

}  // namespace mogra::annotate_http
