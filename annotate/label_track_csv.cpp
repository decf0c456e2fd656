// Label tracks as CSV: a header naming take, first, end, symbol (any order, any case), RFC 4180
// quoting, extra columns kept.
#include "annotate/label_track_internal.h"

#include <string>
#include <vector>

#include "core/text.h"

namespace mogra::label_track_internal {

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
  CsvReader reader(ctx.text, [&ctx](size_t at, const std::string& message) {
    return ctx.problems.Fatal(at, message);
  });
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
