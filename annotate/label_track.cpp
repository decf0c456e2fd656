#include "annotate/label_track.h"

#include "core/json_nesting.h"
#include "core/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace mogra {
namespace {

// Keeps members in file order: the position map pairs values with their offsets in that order.
using Json = nlohmann::ordered_json;

constexpr double kFrameLimit = 4294967296.0;  // frames are uint32_t

bool IsBlank(char c) {
  return c == ' ' || c == '\t';
}
bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
bool IsLineEnd(char c) {
  return c == '\r' || c == '\n';
}
bool IsDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}
size_t SkipBom(std::string_view t) {
  return t.starts_with("\xEF\xBB\xBF") ? 3 : 0;
}

// Text for a message: printable ASCII as is, anything else as \xNN, at most `limit` bytes.
std::string Escape(std::string_view text, size_t limit) {
  std::string out;
  for (size_t i = 0; i < std::min(text.size(), limit); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return out + (text.size() > limit ? "..." : "");
}
std::string Describe(std::string_view token) {
  return "'" + Escape(token, 40) + "'";
}

std::string Number(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// Line starts, so that each of many rows finds its line by binary search.
class LineMap {
 public:
  explicit LineMap(std::string_view text) {
    for (size_t i = 0; i < text.size(); ++i) {
      const bool crlf = text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n';
      if (IsLineEnd(text[i]) && !crlf) starts_.push_back(i + 1);
    }
  }
  size_t Line(size_t offset) const {
    return static_cast<size_t>(std::upper_bound(starts_.begin(), starts_.end(), offset) -
                               starts_.begin());
  }
  size_t Column(size_t offset) const { return offset - starts_[Line(offset) - 1] + 1; }

 private:
  std::vector<size_t> starts_{0};
};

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

std::string TakeLabel(const TakeInfo& take) {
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

// ---- frame numbers -------------------------------------------------------------------------
// JSON numbers and CSV text share one rule: a whole number in [0, 2^32), so "40", 40, 40.0 and
// 4e1 are the same frame and "10.5" is not a frame.
Result<uint32_t> FrameFromDouble(double v, std::string_view what, std::string_view text) {
  const std::string found =
      "expected a frame number for '" + std::string(what) + "', found " + Describe(text);
  if (!std::isfinite(v)) return MakeError(ErrorCode::kInvalidInput, found);
  if (v < 0) return MakeError(ErrorCode::kInvalidInput, found + ": frames cannot be negative");
  if (v != std::floor(v)) {
    return MakeError(
        ErrorCode::kInvalidInput,
        "expected a whole frame number for '" + std::string(what) + "', found " + Describe(text));
  }
  if (v >= kFrameLimit) return MakeError(ErrorCode::kInvalidInput, found + " (too large)");
  return static_cast<uint32_t>(v);
}

Result<uint32_t> FrameFromText(std::string_view text, std::string_view what) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  uint64_t whole = 0;
  const auto [stop, ec] = std::from_chars(begin, end, whole);
  if (!text.empty() && stop == end) {
    return ec == std::errc() ? FrameFromDouble(static_cast<double>(whole), what, text)
                             : FrameFromDouble(kFrameLimit, what, text);
  }
  double value = 0.0;
  const auto parsed = std::from_chars(begin, end, value);
  if (text.empty() || parsed.ptr != end || parsed.ec != std::errc()) {
    return FrameFromDouble(std::nan(""), what, text.empty() ? "" : text);
  }
  return FrameFromDouble(value, what, text);
}

void SetFrames(const Context& ctx, Candidate& c, Result<uint32_t> first, Result<uint32_t> end) {
  if (!first) ctx.problems.Add(c.at, c.first_at, first.error().message);
  if (!end) ctx.problems.Add(c.at, c.end_at, end.error().message);
  if (!first || !end) return;
  c.row.first = *first;
  c.row.end = *end;
  c.has_frames = true;
}

// ---- CSV -----------------------------------------------------------------------------------
struct CsvField {
  std::string value;
  size_t at = 0;
};

// RFC 4180 records; skips blank lines and '#' comment lines between records.
class CsvReader {
 public:
  CsvReader(std::string_view text, const Problems& problems)
      : t_(text), p_(SkipBom(text)), problems_(problems) {}

  // The next record in `fields`, starting at `at`; false at the end of the text.
  Result<bool> Next(std::vector<CsvField>& fields, size_t& at) {
    if (!SkipIgnoredLines()) return false;
    at = p_;
    fields.clear();
    for (;;) {
      auto field = ReadField();
      if (!field) return field.error();
      fields.push_back(std::move(*field));
      if (p_ < t_.size() && t_[p_] == ',') {
        ++p_;
        continue;
      }
      SkipLineEnd();
      return true;
    }
  }

 private:
  bool AtLineEnd() const { return p_ == t_.size() || IsLineEnd(t_[p_]); }
  void SkipLineEnd() {
    if (p_ < t_.size() && t_[p_] == '\r') ++p_;
    if (p_ < t_.size() && t_[p_] == '\n') ++p_;
  }
  void SkipBlanks() {
    while (p_ < t_.size() && IsBlank(t_[p_])) ++p_;
  }
  bool SkipIgnoredLines() {
    for (;;) {
      size_t q = p_;
      while (q < t_.size() && IsBlank(t_[q])) ++q;
      if (q == t_.size()) return false;
      if (!IsLineEnd(t_[q]) && t_[q] != '#') return true;
      p_ = q;
      while (!AtLineEnd()) ++p_;
      SkipLineEnd();
    }
  }
  Result<CsvField> ReadField() {
    SkipBlanks();
    CsvField field{"", p_};
    if (p_ == t_.size() || t_[p_] != '"') {
      const size_t start = p_;
      while (!AtLineEnd() && t_[p_] != ',') ++p_;
      size_t stop = p_;
      while (stop > start && IsBlank(t_[stop - 1])) --stop;
      field.value = std::string(t_.substr(start, stop - start));
      return field;
    }
    for (++p_;; ++p_) {
      if (p_ == t_.size()) {
        return problems_.Fatal(field.at,
                               "expected '\"' to close the quoted field, found end of file");
      }
      if (t_[p_] == '"' && (p_ + 1 == t_.size() || t_[p_ + 1] != '"')) break;
      if (t_[p_] == '"') ++p_;  // "" is one quote
      field.value += t_[p_];
    }
    ++p_;
    SkipBlanks();
    if (!AtLineEnd() && t_[p_] != ',') {
      return problems_.Fatal(p_, "expected ',' or end of line after a quoted field, found " +
                                     Describe(t_.substr(p_, 1)));
    }
    return field;
  }

  std::string_view t_;
  size_t p_;
  const Problems& problems_;
};

struct CsvColumns {
  size_t take = 0, first = 0, end = 0, symbol = 0, count = 0;
  std::vector<std::pair<size_t, std::string>> extras;  // column, name
};

Result<CsvColumns> ReadCsvHeader(const Context& ctx, const std::vector<CsvField>& header,
                                 size_t at) {
  static constexpr const char* kNames[] = {"take", "first", "end", "symbol"};
  CsvColumns columns;
  columns.count = header.size();
  size_t* slots[] = {&columns.take, &columns.first, &columns.end, &columns.symbol};
  std::vector<bool> seen(4, false);
  std::unordered_set<std::string> extra_names;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string name = AsciiLower(header[i].value);
    const auto known = std::find(std::begin(kNames), std::end(kNames), name) - std::begin(kNames);
    const bool duplicate = known < 4 ? seen[known] : !extra_names.insert(header[i].value).second;
    if (duplicate && !name.empty()) {
      return ctx.problems.Fatal(header[i].at, "duplicate column " + Describe(header[i].value));
    }
    if (known < 4) {
      seen[known] = true;
      *slots[known] = i;
    } else if (!name.empty()) {
      columns.extras.emplace_back(i, header[i].value);
    }
  }
  for (size_t k = 0; k < 4; ++k) {
    if (!seen[k]) {
      return ctx.problems.Fatal(at, std::string("expected a header row naming the columns take, "
                                                "first, end, symbol; found no '") +
                                        kNames[k] + "' column");
    }
  }
  return columns;
}

void ReadCsvRow(const Context& ctx, const CsvColumns& columns, const std::vector<CsvField>& f,
                size_t at, std::vector<Candidate>& rows) {
  Candidate& c = ctx.Start(rows, at);
  // Hand-edited rows may stop before trailing extra columns, and spreadsheets pad rows with
  // empty cells: only a missing required field or surplus text is a problem.
  const size_t required = 1 + std::max({columns.take, columns.first, columns.end, columns.symbol});
  size_t surplus = columns.count;
  while (surplus < f.size() && f[surplus].value.empty()) ++surplus;
  if (f.size() < required || surplus < f.size()) {
    const size_t where = f.size() < required ? at : f[surplus].at;
    ctx.problems.Add(at, where,
                     "expected " + std::to_string(columns.count) +
                         " fields as in the header, found " + std::to_string(f.size()));
    return;
  }
  c.take_ref = f[columns.take].value;
  c.take_at = f[columns.take].at;
  c.has_take = true;
  c.first_at = f[columns.first].at;
  c.end_at = f[columns.end].at;
  SetFrames(ctx, c, FrameFromText(f[columns.first].value, "first"),
            FrameFromText(f[columns.end].value, "end"));
  c.row.symbol = f[columns.symbol].value;
  c.symbol_at = f[columns.symbol].at;
  c.has_symbol = true;
  for (const auto& [column, name] : columns.extras) {
    if (column < f.size() && !f[column].value.empty()) c.row.extras[name] = f[column].value;
  }
}

Status ParseCsv(const Context& ctx, std::vector<Candidate>& rows) {
  CsvReader reader(ctx.text, ctx.problems);
  std::vector<CsvField> fields;
  size_t at = SkipBom(ctx.text);
  auto more = reader.Next(fields, at);
  if (!more) return more.error();
  if (!*more) {
    return ctx.problems.Fatal(at,
                              "expected a header row naming the columns take, first, end, "
                              "symbol, found end of file");
  }
  auto columns = ReadCsvHeader(ctx, fields, at);
  if (!columns) return columns.error();
  for (;;) {
    more = reader.Next(fields, at);
    if (!more) return more.error();
    if (!*more) return Status::Ok();
    ReadCsvRow(ctx, *columns, fields, at, rows);
  }
}

// ---- JSON and value positions ----------------------------------------------------------------
size_t SkipString(std::string_view t, size_t i) {
  for (++i; i < t.size(); ++i) {
    if (t[i] == '\\') {
      ++i;
    } else if (t[i] == '"') {
      return i + 1;
    }
  }
  return t.size();
}

// Deep nesting is refused before nlohmann builds it (core/json_nesting.h): no label file needs
// it, and copies and dump() of deep documents recurse.
Status CheckNesting(const Context& ctx) {
  const size_t at = FindJsonNestingBeyond(ctx.text);
  if (at == std::string_view::npos) return Status::Ok();
  return ctx.problems.Fatal(at, "JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                    " levels of arrays and objects (expected at most " +
                                    std::to_string(kMaxJsonDepth) + ", found more)");
}

Result<Json> ParseJson(const Context& ctx) {
  MOGRA_TRY(CheckNesting(ctx));
  try {
    return Json::parse(ctx.text.data(), ctx.text.data() + ctx.text.size());
  } catch (const Json::parse_error& e) {
    // e.byte counts the characters read, the offending one included.
    const size_t at = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, ctx.text.size());
    const std::string what = e.what();
    const size_t syntax = what.find("syntax error");
    return ctx.problems.Fatal(
        at, "invalid JSON: " + Escape(what.substr(syntax == std::string::npos ? 0 : syntax), 200));
  } catch (const Json::out_of_range& e) {  // a number beyond double, reported without position
    const std::string what = e.what();
    const size_t quote = what.find('\'');
    const std::string token =
        quote == std::string::npos ? "" : what.substr(quote + 1, what.size() - quote - 2);
    const size_t at = token.empty() ? 0 : ctx.text.find(token);
    return ctx.problems.Fatal(
        at == std::string_view::npos ? 0 : at,
        "expected a number within the range of a double, found " + Describe(token));
  } catch (const std::exception& e) {
    return ctx.problems.Fatal(0, "invalid JSON: " + Escape(e.what(), 200));
  }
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

// What a value is, for "found ..." in messages.
std::string Found(const Json& v) {
  if (v.is_string()) return "the string " + Describe(v.get<std::string>());
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  return v.dump();
}

std::string ExtraText(const Json& v) {
  return v.is_string() ? v.get<std::string>()
                       : v.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Result<uint32_t> FrameFromJson(const Json& v, std::string_view what) {
  if (v.is_number_unsigned()) {
    const uint64_t n = v.get<uint64_t>();
    return FrameFromDouble(n < kFrameLimit ? static_cast<double>(n) : kFrameLimit, what, v.dump());
  }
  if (v.is_number()) return FrameFromDouble(v.get<double>(), what, v.dump());
  return MakeError(ErrorCode::kInvalidInput,
                   "expected a frame number for '" + std::string(what) + "', found " + Found(v));
}

// ---- JSON rows -----------------------------------------------------------------------------
void ReadJsonTake(const Context& ctx, const JsonPositions& pos, const Json& take, Candidate& c) {
  c.take_at = pos(take);
  if (take.is_string()) c.take_ref = take.get<std::string>();
  if (take.is_number_unsigned()) c.take_ref = "take:" + std::to_string(take.get<uint64_t>());
  c.has_take = take.is_string() || take.is_number_unsigned();
  if (!c.has_take) {
    ctx.problems.Add(c.at, c.take_at, "expected a take (an id or a name), found " + Found(take));
  }
}

void ReadJsonSymbol(const Context& ctx, const JsonPositions& pos, const Json& symbol,
                    Candidate& c) {
  c.symbol_at = pos(symbol);
  c.has_symbol = symbol.is_string();
  if (c.has_symbol) {
    c.row.symbol = symbol.get<std::string>();
  } else {
    ctx.problems.Add(c.at, c.symbol_at, "expected a symbol string, found " + Found(symbol));
  }
}

void ReadJsonRow(const Context& ctx, const JsonPositions& pos, const Json& item,
                 std::vector<Candidate>& rows) {
  static constexpr const char* kNames[] = {"take", "first", "end", "symbol"};
  Candidate& c = ctx.Start(rows, pos(item));
  if (!item.is_object()) {
    ctx.problems.Add(
        c.at, c.at,
        "expected a label row {\"take\", \"first\", \"end\", \"symbol\"}, found " + Found(item));
    return;
  }
  const Json* fields[4] = {nullptr, nullptr, nullptr, nullptr};
  for (auto it = item.begin(); it != item.end(); ++it) {
    const auto k = std::find(std::begin(kNames), std::end(kNames), it.key()) - std::begin(kNames);
    if (k < 4) {
      fields[k] = &it.value();
    } else if (std::string text = ExtraText(it.value()); !text.empty()) {
      c.row.extras[it.key()] = std::move(text);
    }
  }
  for (size_t k = 0; k < 4; ++k) {
    if (fields[k]) continue;
    ctx.problems.Add(c.at, c.at,
                     std::string("expected a member \"") + kNames[k] + "\" in the row, found none");
  }
  if (fields[0]) ReadJsonTake(ctx, pos, *fields[0], c);
  if (fields[1] && fields[2]) {
    c.first_at = pos(*fields[1]);
    c.end_at = pos(*fields[2]);
    SetFrames(ctx, c, FrameFromJson(*fields[1], "first"), FrameFromJson(*fields[2], "end"));
  }
  if (fields[3]) ReadJsonSymbol(ctx, pos, *fields[3], c);
}

Status ParseJsonRows(const Context& ctx, std::vector<Candidate>& rows) {
  auto doc = ParseJson(ctx);
  if (!doc) return doc.error();
  JsonPositions pos;
  MOGRA_TRY(pos.Build(ctx, *doc));
  if (!doc->is_array()) {
    return ctx.problems.Fatal(pos(*doc), "expected an array of label rows, found " + Found(*doc));
  }
  for (const Json& item : *doc) ReadJsonRow(ctx, pos, item, rows);
  return Status::Ok();
}

// ---- BABEL ---------------------------------------------------------------------------------
const Json* Member(const Json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// The take of one sequence; see ParseLabelTrack in the header for the order of the rules.
Result<const TakeInfo*> BabelTake(const Context& ctx, const std::string& key, const Json& seq) {
  const Json* feat_p = Member(seq, "feat_p");
  if (feat_p && !feat_p->is_string()) feat_p = nullptr;
  const std::string path = feat_p ? feat_p->get<std::string>() : "";
  const auto& mapping = ctx.options.babel_takes;
  auto mapped = mapping.find(key);
  if (mapped == mapping.end() && feat_p) mapped = mapping.find(path);
  if (mapped != mapping.end()) return ctx.takes.Resolve(mapped->second);
  if (const Json* take = Member(seq, "take")) {
    if (take->is_number_unsigned()) {
      return ctx.takes.Resolve("take:" + std::to_string(take->get<uint64_t>()));
    }
    if (take->is_string()) return ctx.takes.Resolve(take->get<std::string>());
    return MakeError(ErrorCode::kInvalidInput,
                     "expected a take (an id or a name), found " + Found(*take));
  }
  if (!feat_p) {
    return MakeError(ErrorCode::kInvalidInput,
                     "expected a \"take\" or \"feat_p\" member, or a babel_takes mapping");
  }
  std::string stem = path.substr(path.find_last_of("/\\") + 1);  // npos + 1 == 0
  stem = stem.substr(0, stem.find_last_of('.'));
  if (stem.ends_with("_poses")) stem.resize(stem.size() - 6);
  auto take = ctx.takes.ByName(stem);
  if (take) return take;
  return MakeError(take.error().code,
                   take.error().message + " (from feat_p " + Describe(path) + ")");
}

// frame_ann, else the first of frame_anns (the extra files list several annotators).
const Json* Annotation(const Json& seq, const char* single, const char* list) {
  const Json* one = Member(seq, single);
  if (one && !one->is_null()) return one;
  const Json* many = Member(seq, list);
  return many && many->is_array() && !many->empty() ? &(*many)[0] : nullptr;
}

// Nearest frame boundary; exact halves (within 1e-6 frame) round up. See the header.
uint32_t RoundFrame(double frames) {
  const double x = std::clamp(frames, 0.0, kFrameLimit - 1);
  const double below = std::floor(x);
  return static_cast<uint32_t>(x - below >= 0.5 - 1e-6 ? below + 1 : below);
}

// The label chosen by options.babel_label, white space runs turned into '_'.
void ReadBabelSymbol(const Context& ctx, const JsonPositions& pos, const Json& seg, Candidate& c) {
  static constexpr const char* kFields[] = {"proc_label", "raw_label", "act_cat"};
  const char* field = kFields[static_cast<int>(ctx.options.babel_label)];
  const Json* v = Member(seg, field);
  c.symbol_at = v ? pos(*v) : c.at;
  if (v && v->is_array() && !v->empty()) v = &(*v)[0];
  if (!v || !v->is_string()) {
    const std::string found = v ? Found(*v) : "none";
    ctx.problems.Add(c.at, c.symbol_at,
                     "expected a label string for \"" + std::string(field) + "\", found " + found);
    return;
  }
  bool gap = false;
  for (const char ch : v->get<std::string>()) {
    if (IsSpace(ch)) {
      gap = !c.row.symbol.empty();
      continue;
    }
    if (gap) c.row.symbol += '_';
    gap = false;
    c.row.symbol += ch;
  }
  c.has_symbol = true;
}

Result<double> Seconds(const Json* v, const char* name) {
  if (v && v->is_number() && v->get<double>() >= 0) return v->get<double>();
  return MakeError(ErrorCode::kInvalidInput, std::string("expected a time in seconds >= 0 for \"") +
                                                 name + "\", found " + (v ? Found(*v) : "none"));
}

void ReadBabelTimes(const Context& ctx, const JsonPositions& pos, const Json& seg, Candidate& c) {
  const TakeInfo& take = *c.take;
  const Json* start_v = Member(seg, "start_t");
  const Json* end_v = Member(seg, "end_t");
  c.first_at = start_v ? pos(*start_v) : c.at;
  c.end_at = end_v ? pos(*end_v) : c.at;
  const auto start = Seconds(start_v, "start_t");
  const auto end = Seconds(end_v, "end_t");
  if (!start) ctx.problems.Add(c.at, c.first_at, start.error().message);
  if (!end) ctx.problems.Add(c.at, c.end_at, end.error().message);
  if (!start || !end) return;
  if (!(take.frame_time > 0)) {
    ctx.problems.Add(
        c.at, c.at,
        "take " + TakeLabel(take) + " has no frame time: cannot convert seconds to frames");
    return;
  }
  const double duration = take.frames * take.frame_time;
  if (*end > duration + ctx.options.babel_overrun_seconds) {
    ctx.problems.Add(c.at, c.end_at,
                     "expected end_t <= " + Number(duration) + " s (take " + TakeLabel(take) +
                         " has " + std::to_string(take.frames) + " frames of " +
                         Number(take.frame_time) + " s), found " + Number(*end) +
                         ": past the end by more than " +
                         Number(ctx.options.babel_overrun_seconds) + " s");
    return;
  }
  c.row.first = std::min(RoundFrame(*start / take.frame_time), take.frames);
  c.row.end = std::min(RoundFrame(*end / take.frame_time), take.frames);
  c.has_frames = true;
  c.seconds = " (from start_t " + Number(*start) + " s, end_t " + Number(*end) + " s)";
}

void ReadBabelSegment(const Context& ctx, const JsonPositions& pos, const Json& seg,
                      const TakeInfo& take, bool whole, std::vector<Candidate>& rows) {
  Candidate& c = ctx.Start(rows, pos(seg));
  c.take = &take;
  c.has_take = true;
  if (!seg.is_object()) {
    ctx.problems.Add(c.at, c.at, "expected a BABEL segment object, found " + Found(seg));
    return;
  }
  static constexpr const char* kKnown[] = {"start_t", "end_t", "proc_label", "raw_label",
                                           "act_cat"};
  for (auto it = seg.begin(); it != seg.end(); ++it) {
    if (std::find(std::begin(kKnown), std::end(kKnown), it.key()) != std::end(kKnown)) continue;
    if (std::string text = ExtraText(it.value()); !text.empty()) {
      c.row.extras[it.key()] = std::move(text);
    }
  }
  ReadBabelSymbol(ctx, pos, seg, c);
  if (whole) {  // a sequence label: BABEL takes it to span the whole sequence
    c.row.end = take.frames;
    c.has_frames = true;
  } else {
    ReadBabelTimes(ctx, pos, seg, c);
  }
}

void ReadBabelSequence(const Context& ctx, const JsonPositions& pos, const std::string& key,
                       const Json& seq, std::vector<Candidate>& rows) {
  const size_t at = pos(seq);
  if (!seq.is_object()) {
    ctx.problems.Add(at, at, "expected a BABEL sequence object, found " + Found(seq));
    return;
  }
  const auto take = BabelTake(ctx, key, seq);
  if (!take) {
    const bool skip =
        ctx.options.skip_unknown_babel_sequences && take.error().code == ErrorCode::kNotFound;
    if (!skip) ctx.problems.Add(at, at, "sequence " + Describe(key) + ": " + take.error().message);
    return;
  }
  const Json* frame_ann = Annotation(seq, "frame_ann", "frame_anns");
  const Json* ann = frame_ann ? frame_ann : Annotation(seq, "seq_ann", "seq_anns");
  if (!ann) return;  // nothing labelled
  const Json* labels = Member(*ann, "labels");
  if (!labels || !labels->is_array()) {
    ctx.problems.Add(at, pos(*ann),
                     "expected an annotation object with a \"labels\" array, found " +
                         (labels ? Found(*labels) : Found(*ann)));
    return;
  }
  for (const Json& seg : *labels) ReadBabelSegment(ctx, pos, seg, **take, !frame_ann, rows);
}

Status ParseBabel(const Context& ctx, std::vector<Candidate>& rows) {
  auto doc = ParseJson(ctx);
  if (!doc) return doc.error();
  JsonPositions pos;
  MOGRA_TRY(pos.Build(ctx, *doc));
  if (!doc->is_object()) {
    return ctx.problems.Fatal(pos(*doc),
                              "expected an object of BABEL sequences keyed by "
                              "babel_sid, found " +
                                  Found(*doc));
  }
  for (auto it = doc->begin(); it != doc->end(); ++it) {
    ReadBabelSequence(ctx, pos, it.key(), it.value(), rows);
  }
  return Status::Ok();
}

// ---- validation ----------------------------------------------------------------------------
void CheckRow(const Context& ctx, Candidate& c) {
  if (c.has_take && !c.take) {
    const auto take = ctx.takes.Resolve(c.take_ref);
    if (take) c.take = *take;
    if (!take) ctx.problems.Add(c.at, c.take_at, take.error().message);
  }
  if (c.has_frames && c.row.first >= c.row.end) {
    ctx.problems.Add(c.at, c.first_at,
                     "expected first < end, found first " + std::to_string(c.row.first) + ", end " +
                         std::to_string(c.row.end) + ": an empty range" + c.seconds);
  } else if (c.has_frames && c.take && c.row.end > c.take->frames) {
    ctx.problems.Add(c.at, c.end_at,
                     "expected end <= " + std::to_string(c.take->frames) + " (the frames of take " +
                         TakeLabel(*c.take) + "), found " + std::to_string(c.row.end));
  }
  if (c.has_symbol && c.row.symbol.empty()) {
    ctx.problems.Add(c.at, c.symbol_at, "expected a symbol, found an empty one");
  } else if (c.has_symbol && std::any_of(c.row.symbol.begin(), c.row.symbol.end(), IsSpace)) {
    ctx.problems.Add(c.at, c.symbol_at,
                     "expected a symbol without white space, found " + Describe(c.row.symbol));
  }
}

bool InRange(const Candidate& c) {
  return c.take && c.has_frames && c.row.first < c.row.end && c.row.end <= c.take->frames;
}

// Sorted by take and range, duplicates sit side by side and an overlap shows as a row starting
// before the furthest end seen so far in its take.
void CheckOverlaps(const Context& ctx, std::vector<Candidate>& rows) {
  std::vector<const Candidate*> order;
  for (const Candidate& c : rows) {
    if (InRange(c)) order.push_back(&c);
  }
  std::sort(order.begin(), order.end(), [](const Candidate* a, const Candidate* b) {
    return std::tie(a->take->id, a->row.first, a->row.end, a->row.symbol, a->at) <
           std::tie(b->take->id, b->row.first, b->row.end, b->row.symbol, b->at);
  });
  const Candidate* reach = nullptr;  // the row with the furthest end in the current take
  const Candidate* run = nullptr;    // the first of a run of equal rows
  for (const Candidate* c : order) {
    if (reach && reach->take != c->take) reach = run = nullptr;
    if (run && run->row.first == c->row.first && run->row.end == c->row.end &&
        run->row.symbol == c->row.symbol) {
      ctx.problems.Add(c->at, c->at,
                       "duplicate row: the same take, frames and symbol as line " +
                           std::to_string(run->row.line));
      continue;
    }
    run = c;
    if (!ctx.options.allow_overlaps && reach && c->row.first < reach->row.end) {
      const Candidate* a = reach->at < c->at ? reach : c;  // a comes first in the file
      const Candidate* b = a == c ? reach : c;
      ctx.problems.Add(b->at, b->at,
                       "rows at lines " + std::to_string(a->row.line) + " and " +
                           std::to_string(b->row.line) + " overlap on take " + TakeLabel(*c->take) +
                           ": frames [" + std::to_string(a->row.first) + ", " +
                           std::to_string(a->row.end) + ") and [" + std::to_string(b->row.first) +
                           ", " + std::to_string(b->row.end) +
                           ") (overlaps are allowed only with allow_overlaps)");
    }
    if (!reach || c->row.end > reach->row.end) reach = c;
  }
}

// ---- writers -------------------------------------------------------------------------------
std::string JsonString(const std::string& s) {
  return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

// CSV column names match case-insensitively, JSON member names exactly.
bool IsRowField(const std::string& name, bool fold_case) {
  static constexpr std::string_view kOwn[] = {"take", "first", "end", "symbol"};
  const std::string key = fold_case ? AsciiLower(name) : name;
  return std::find(std::begin(kOwn), std::end(kOwn), key) != std::end(kOwn);
}

// Quoted when reading it back unquoted would change it (see CsvReader).
std::string CsvCell(const std::string& v) {
  const bool quote = !v.empty() && (v.find_first_of(",\"\r\n") != std::string::npos ||
                                    IsBlank(v.front()) || IsBlank(v.back()) || v.front() == '#');
  if (!quote) return v;
  std::string out = "\"";
  for (const char c : v) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string WriteCsv(std::span<const LabelRow> rows, const TakeIndex& takes) {
  std::vector<std::string> extras;  // sorted union of extra names
  for (const LabelRow& row : rows) {
    for (const auto& [name, value] : row.extras) {
      if (!IsRowField(name, true) && !name.empty()) {
        extras.push_back(name);
      }
    }
  }
  std::sort(extras.begin(), extras.end());
  extras.erase(std::unique(extras.begin(), extras.end()), extras.end());
  std::string out = "take,first,end,symbol";
  for (const std::string& name : extras) out += "," + CsvCell(name);
  out += "\n";
  for (const LabelRow& row : rows) {
    out += CsvCell(takes.RefFor(*takes.Find(row.take_id))) + "," + std::to_string(row.first) + "," +
           std::to_string(row.end) + "," + CsvCell(row.symbol);
    for (const std::string& name : extras) {
      const auto it = row.extras.find(name);
      out += "," + (it == row.extras.end() ? std::string() : CsvCell(it->second));
    }
    out += "\n";
  }
  return out;
}

std::string WriteJsonRows(std::span<const LabelRow> rows, const TakeIndex& takes) {
  std::string out = "[";
  for (size_t i = 0; i < rows.size(); ++i) {
    const LabelRow& row = rows[i];
    out += i == 0 ? "\n  {" : ",\n  {";
    out += "\"take\": " + JsonString(takes.RefFor(*takes.Find(row.take_id))) +
           ", \"first\": " + std::to_string(row.first) + ", \"end\": " + std::to_string(row.end) +
           ", \"symbol\": " + JsonString(row.symbol);
    for (const auto& [name, value] : row.extras) {
      if (IsRowField(name, false)) continue;
      out += ", " + JsonString(name) + ": " + JsonString(value);
    }
    out += "}";
  }
  return out + (rows.empty() ? "]\n" : "\n]\n");
}

Result<std::string> WriteBabel(std::span<const LabelRow> rows, const TakeIndex& takes) {
  Json doc = Json::object();
  for (const LabelRow& row : rows) {
    const TakeInfo& take = *takes.Find(row.take_id);
    if (!(take.frame_time > 0)) {
      return MakeError(ErrorCode::kInvalidInput,
                       "take " + TakeLabel(take) + " has no frame time: cannot write seconds");
    }
    Json& seq = doc[std::to_string(take.id)];
    if (seq.is_null()) {
      seq = {{"babel_sid", take.id}, {"take", takes.RefFor(take)},
             {"feat_p", take.name},  {"dur", take.frames * take.frame_time},
             {"seq_ann", nullptr},   {"frame_ann", {{"labels", Json::array()}}}};
    }
    Json segment = {{"proc_label", row.symbol},
                    {"raw_label", row.symbol},
                    {"act_cat", Json::array({row.symbol})},
                    {"start_t", row.first * take.frame_time},
                    {"end_t", row.end * take.frame_time}};
    for (const auto& [name, value] : row.extras) {
      if (!segment.contains(name)) segment[name] = value;
    }
    seq["frame_ann"]["labels"].push_back(std::move(segment));
  }
  return doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace

std::string_view LabelFormatName(LabelFormat format) {
  switch (format) {
    case LabelFormat::kCsv:
      return "csv";
    case LabelFormat::kJson:
      return "json";
    case LabelFormat::kBabel:
      return "babel";
  }
  return "unknown";
}

std::optional<LabelFormat> LabelFormatFromName(std::string_view name) {
  for (const LabelFormat f : {LabelFormat::kCsv, LabelFormat::kJson, LabelFormat::kBabel}) {
    if (AsciiLower(name) == LabelFormatName(f)) return f;
  }
  return std::nullopt;
}

Result<LabelFormat> DetectLabelFormat(std::string_view file_name, std::string_view text) {
  const size_t dot = file_name.find_last_of('.');
  const std::string extension = dot == std::string_view::npos ? "" : AsciiLower(file_name.substr(dot));
  if (extension == ".csv") return LabelFormat::kCsv;
  size_t i = SkipBom(text);
  while (i < text.size() && IsSpace(text[i])) ++i;
  if (i < text.size() && text[i] == '[') return LabelFormat::kJson;
  if (i < text.size() && text[i] == '{') return LabelFormat::kBabel;
  if (extension != ".json") return LabelFormat::kCsv;
  const LineMap lines(text);
  const Problems problems(file_name, lines, 1);
  return problems.Fatal(i, "expected '[' (label rows) or '{' (BABEL sequences), found " +
                               (i < text.size() ? Describe(text.substr(i, 1)) : "end of file"));
}

Result<std::vector<LabelRow>> ParseLabelTrack(std::string_view text, std::string_view file_name,
                                              LabelFormat format, std::span<const TakeInfo> takes,
                                              const LabelTrackOptions& options) {
  const LineMap lines(text);
  Problems problems(file_name, lines, options.max_reported_problems);
  const TakeIndex index(takes);
  const Context ctx{text, problems, lines, index, options};
  std::vector<Candidate> rows;
  const Status read = format == LabelFormat::kCsv    ? ParseCsv(ctx, rows)
                      : format == LabelFormat::kJson ? ParseJsonRows(ctx, rows)
                                                     : ParseBabel(ctx, rows);
  if (!read) return read.error();
  for (Candidate& c : rows) CheckRow(ctx, c);
  CheckOverlaps(ctx, rows);
  if (!problems.empty()) return problems.ToError();
  std::vector<LabelRow> out;
  out.reserve(rows.size());
  for (Candidate& c : rows) {
    c.row.take_id = c.take->id;
    out.push_back(std::move(c.row));
  }
  return out;
}

Result<std::string> WriteLabelTrack(std::span<const LabelRow> rows, LabelFormat format,
                                    std::span<const TakeInfo> takes) {
  const TakeIndex index(takes);
  for (const LabelRow& row : rows) {
    if (!index.Find(row.take_id)) {
      return MakeError(ErrorCode::kNotFound,
                       "cannot write label row: no take has id " + std::to_string(row.take_id));
    }
  }
  try {
    if (format == LabelFormat::kCsv) return WriteCsv(rows, index);
    if (format == LabelFormat::kJson) return WriteJsonRows(rows, index);
    return WriteBabel(rows, index);
  } catch (const std::exception& e) {  // nlohmann; not expected with error_handler_t::replace
    return MakeError(ErrorCode::kInternal, std::string("writing labels: ") + e.what());
  }
}

}  // namespace mogra
