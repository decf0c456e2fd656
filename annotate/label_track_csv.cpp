// Label tracks as CSV: a header naming take, first, end, symbol (any order, any case), RFC 4180
// quoting, extra columns kept.
#include "annotate/label_track_internal.h"

#include <string>
#include <vector>

#include "core/text.h"

namespace mogra::label_track_internal {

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

}  // namespace mogra::label_track_internal
