// Internal to annotate/label_track*.cpp: what the readers and writers of the label track
// formats share (positions and problems, take references, frame numbers, a row as read). One
// file per format: label_track_csv.cpp, label_track_json.cpp (JSON rows and the JSON rescanner
// BABEL also reads through), label_track_babel.cpp, label_track_writers.cpp; label_track.cpp
// holds format detection, validation and the public entry points.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "annotate/label_track.h"
#include "core/csv_reader.h"
#include "core/result.h"

namespace mogra::label_track_internal {

using csv::CsvField;
using csv::CsvReader;
using csv::Describe;
using csv::Escape;
using csv::IsBlank;
using csv::IsLineEnd;
using csv::LineMap;
using csv::SkipBom;

// Keeps members in file order: the position map pairs values with their offsets in that order.
using Json = nlohmann::ordered_json;

inline constexpr double kFrameLimit = 4294967296.0;  // frames are uint32_t

inline bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
inline bool IsDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

inline std::string Number(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// Row problems, collected so that one run reports every bad row, in file order.
class Problems {
 public:
  Problems(std::string_view file, const LineMap& lines, size_t max_shown)
      : file_(file), lines_(lines), max_shown_(std::max<size_t>(1, max_shown)) {}

  std::string Where(size_t at) const {
    return std::string(file_) + ":" + std::to_string(lines_.Line(at)) + ":" +
           std::to_string(lines_.Column(at)) + ": ";
  }
  // A problem that stops reading (the file's structure is in doubt).
  Error Fatal(size_t at, const std::string& message) const {
    return MakeError(ErrorCode::kInvalidInput, Where(at) + message);
  }
  // A problem at `at` in the row (or BABEL sequence) starting at `row_at`.
  void Add(size_t row_at, size_t at, const std::string& message) {
    list_.push_back({at, Where(at) + message});
    bad_rows_.insert(row_at);
  }
  bool empty() const { return list_.empty(); }

  Error ToError() {
    std::stable_sort(list_.begin(), list_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string message;
    for (size_t i = 0; i < std::min(list_.size(), max_shown_); ++i)
      message += list_[i].second + "\n";
    if (list_.size() > max_shown_) {
      message += "... and " + std::to_string(list_.size() - max_shown_) + " more problems\n";
    }
    message += std::string(file_) + ": " + std::to_string(list_.size()) + " problem(s) in " +
               std::to_string(bad_rows_.size()) + " row(s); no row was applied";
    return MakeError(ErrorCode::kInvalidInput, message);
  }

 private:
  std::string_view file_;
  const LineMap& lines_;
  size_t max_shown_;
  std::vector<std::pair<size_t, std::string>> list_;
  std::unordered_set<size_t> bad_rows_;
};

// Take references: "take:<id>", "<id>" or a name.
class TakeIndex {
 public:
  explicit TakeIndex(std::span<const TakeInfo> takes) {
    for (const TakeInfo& take : takes) {
      by_id_.emplace(take.id, &take);
      by_name_[take.name].push_back(&take);
    }
  }
  Result<const TakeInfo*> Resolve(std::string_view ref) const {
    if (ref.empty()) return Invalid("expected a take (an id or a name), found an empty field");
    const bool prefixed = ref.starts_with("take:");
    const std::string_view digits = prefixed ? ref.substr(5) : ref;
    if (IsDigits(digits)) {
      int64_t id = -1;
      const auto parsed = std::from_chars(digits.data(), digits.data() + digits.size(), id);
      const TakeInfo* take = parsed.ec == std::errc() ? Find(id) : nullptr;
      if (take) return take;
      return MakeError(ErrorCode::kNotFound,
                       "unknown take " + Describe(ref) + ": no take has id " + std::string(digits));
    }
    if (prefixed) return Invalid("expected a take id after 'take:', found " + Describe(ref));
    return ByName(ref);
  }
  Result<const TakeInfo*> ByName(std::string_view name) const {
    const auto it = by_name_.find(std::string(name));
    if (it == by_name_.end()) {
      return MakeError(ErrorCode::kNotFound, "unknown take " + Describe(name));
    }
    if (it->second.size() > 1) {
      return Invalid("take name " + Describe(name) +
                     " is ambiguous (take:" + std::to_string(it->second[0]->id) +
                     ", take:" + std::to_string(it->second[1]->id) + "...): write take:<id>");
    }
    return it->second[0];
  }
  const TakeInfo* Find(int64_t id) const {
    const auto it = by_id_.find(id);
    return it == by_id_.end() ? nullptr : it->second;
  }
  // The name when it reads back to this take, else take:<id>.
  std::string RefFor(const TakeInfo& take) const {
    const auto back = Resolve(take.name);
    if (back && *back == &take) return take.name;
    return "take:" + std::to_string(take.id);
  }

 private:
  static Error Invalid(std::string message) {
    return MakeError(ErrorCode::kInvalidInput, std::move(message));
  }
  std::unordered_map<int64_t, const TakeInfo*> by_id_;
  std::unordered_map<std::string, std::vector<const TakeInfo*>> by_name_;
};

inline std::string TakeLabel(const TakeInfo& take) {
  return Describe(take.name) + " (take:" + std::to_string(take.id) + ")";
}

// A row as read, with where each field was, before validation.
struct Candidate {
  LabelRow row;
  size_t at = 0, take_at = 0, first_at = 0, end_at = 0, symbol_at = 0;  // byte offsets
  std::string take_ref;  // CSV and JSON rows; BABEL resolves `take` itself
  const TakeInfo* take = nullptr;
  bool has_take = false, has_frames = false, has_symbol = false;  // read without a problem
  std::string seconds;  // BABEL: the times the frames came from, for range messages
};

struct Context {
  std::string_view text;
  Problems& problems;
  const LineMap& lines;
  const TakeIndex& takes;
  const LabelTrackOptions& options;

  Candidate& Start(std::vector<Candidate>& rows, size_t at) const {
    Candidate& c = rows.emplace_back();
    c.at = at;
    c.row.line = lines.Line(at);
    return c;
  }
};

// ---- frame numbers (label_track.cpp) -------------------------------------------------------
// JSON numbers and CSV text share one rule: a whole number in [0, 2^32), so "40", 40, 40.0 and
// 4e1 are the same frame and "10.5" is not a frame.
Result<uint32_t> FrameFromDouble(double v, std::string_view what, std::string_view text);
Result<uint32_t> FrameFromText(std::string_view text, std::string_view what);
void SetFrames(const Context& ctx, Candidate& c, Result<uint32_t> first, Result<uint32_t> end);

// ---- JSON and value positions (label_track_json.cpp) ---------------------------------------
inline size_t SkipString(std::string_view t, size_t i) {
  for (++i; i < t.size(); ++i) {
    if (t[i] == '\\') {
      ++i;
    } else if (t[i] == '"') {
      return i + 1;
    }
  }
  return t.size();
}

// Byte offset of every value of a parsed document (nlohmann reports positions only for syntax
// errors): a structural rescan of the text lists value offsets in document order, and a
// pre-order walk of the document pairs them up. Duplicate keys are refused, as nlohmann would
// keep only the last one (and the pairing would slip).
class JsonPositions {
 public:
  Status Build(const Context& ctx, const Json& doc) {
    std::vector<size_t> offsets;
    MOGRA_TRY(Scan(ctx, offsets));
    std::vector<const Json*> stack{&doc};
    size_t next = 0;
    while (!stack.empty()) {
      const Json* value = stack.back();
      stack.pop_back();
      if (next == offsets.size()) return MakeError(ErrorCode::kInternal, "JSON position map");
      map_[value] = offsets[next++];
      if (!value->is_structured()) continue;
      for (auto it = value->rbegin(); it != value->rend(); ++it) stack.push_back(&*it);
    }
    return Status::Ok();
  }
  size_t operator()(const Json& value) const {
    const auto it = map_.find(&value);
    return it == map_.end() ? 0 : it->second;
  }

 private:
  // Assumes valid JSON (nlohmann accepted it); every access is still bounds-checked.
  static Status Scan(const Context& ctx, std::vector<size_t>& offsets) {
    const std::string_view t = ctx.text;
    std::vector<std::unordered_set<std::string>> keys;  // per open container (empty for arrays)
    std::vector<bool> is_object;
    enum { kValue, kKey, kAfter } next = kValue;
    size_t i = SkipBom(t);
    const auto at = [&](size_t k) { return k < t.size() ? t[k] : '\0'; };
    for (;;) {
      while (IsSpace(at(i))) ++i;
      if (i >= t.size() && !(next == kAfter && is_object.empty())) {
        return MakeError(ErrorCode::kInternal, "JSON position scan ran past the end");
      }
      if (next == kValue) {
        offsets.push_back(i);
        const char c = t[i];
        if (c == '{' || c == '[') {
          is_object.push_back(c == '{');
          keys.emplace_back();
          for (++i; IsSpace(at(i));) ++i;
          next = c == '{' ? kKey : kValue;
          if (at(i) == '}' || at(i) == ']') {  // empty: closed at once
            ++i;
            is_object.pop_back();
            keys.pop_back();
            next = kAfter;
          }
          continue;
        }
        if (c == '"') {
          i = SkipString(t, i);
        } else {
          while (i < t.size() && !IsSpace(t[i]) && t[i] != ',' && t[i] != ']' && t[i] != '}') ++i;
        }
        next = kAfter;
      } else if (next == kKey) {
        const size_t key_at = i;
        i = SkipString(t, i);
        const std::string key = KeyText(t.substr(key_at, i - key_at));
        if (!keys.back().insert(key).second) {
          return ctx.problems.Fatal(
              key_at, "expected each key once per object, found " + Describe(key) + " again");
        }
        while (IsSpace(at(i))) ++i;
        ++i;  // ':'
        next = kValue;
      } else {
        if (is_object.empty()) return Status::Ok();
        if (t[i++] == ',') {
          next = is_object.back() ? kKey : kValue;
        } else {
          is_object.pop_back();
          keys.pop_back();
        }
      }
    }
  }
  static std::string KeyText(std::string_view quoted) {
    if (quoted.find('\\') == std::string_view::npos) {
      return std::string(quoted.substr(1, quoted.size() >= 2 ? quoted.size() - 2 : 0));
    }
    const Json key = Json::parse(quoted.begin(), quoted.end(), nullptr, false);
    return key.is_string() ? key.get<std::string>() : std::string(quoted);
  }

  std::unordered_map<const Json*, size_t> map_;
};

Result<Json> ParseJson(const Context& ctx);
// What a value is, for "found ..." in messages.
std::string Found(const Json& v);
std::string ExtraText(const Json& v);
Result<uint32_t> FrameFromJson(const Json& v, std::string_view what);

// ---- the readers, one per format -------------------------------------------------------------
Status ParseCsv(const Context& ctx, std::vector<Candidate>& rows);       // label_track_csv.cpp
Status ParseJsonRows(const Context& ctx, std::vector<Candidate>& rows);  // label_track_json.cpp
Status ParseBabel(const Context& ctx, std::vector<Candidate>& rows);     // label_track_babel.cpp

// ---- the writers (label_track_writers.cpp) ---------------------------------------------------
std::string WriteCsv(std::span<const LabelRow> rows, const TakeIndex& takes);
std::string WriteJsonRows(std::span<const LabelRow> rows, const TakeIndex& takes);
Result<std::string> WriteBabel(std::span<const LabelRow> rows, const TakeIndex& takes);

}  // namespace mogra::label_track_internal
