// The label track writers: CSV, JSON rows, BABEL JSON (WriteLabelTrack).
#include "annotate/label_track_internal.h"

#include <exception>
#include <string>

#include "core/text.h"

namespace mogra {
namespace label_track_internal {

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

}  // namespace label_track_internal

using namespace label_track_internal;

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
