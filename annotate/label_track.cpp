#include "annotate/label_track.h"

#include <algorithm>
#include <string>
#include <tuple>

#include "annotate/label_track_internal.h"
#include "core/text.h"

namespace mogra {
namespace label_track_internal {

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

}  // namespace label_track_internal

using namespace label_track_internal;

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
  const std::string extension =
      dot == std::string_view::npos ? "" : AsciiLower(file_name.substr(dot));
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

}  // namespace mogra
