#include "db/label_tracks.h"

#include <algorithm>
#include <charconv>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "db/relate.h"

namespace mogra {
namespace {

// The shortest text that reads back to the same double.
std::string ExactNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::optional<uint32_t> ParseFrame(std::string_view text) {
  uint32_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t semicolon = std::min(text.find(';', start), text.size());
    std::string item = text.substr(start, semicolon - start);
    const size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos) items.push_back(item.substr(a, b - a + 1));
    start = semicolon + 1;
  }
  return items;
}

struct RowRelation {
  std::string kind, partner;
  std::optional<uint32_t> frame_a, frame_b;
};

struct ParsedRow {
  const LabelRow* row = nullptr;
  NewClip clip;
  std::string name;
  std::vector<std::pair<std::string, uint32_t>> events;
  std::vector<RowRelation> relations;
};

class Problems {
 public:
  explicit Problems(const std::string& file) : file_(file) {}
  void Add(const LabelRow& row, const std::string& message) {
    ++count_;
    if (count_ <= 20) text_ += file_ + ":" + std::to_string(row.line) + ": " + message + "\n";
  }
  Status Result() const {
    if (count_ == 0) return Status::Ok();
    return MakeError(
        ErrorCode::kInvalidInput,
        text_ + std::to_string(count_) + " problem(s) in the extra columns; no row was applied");
  }

 private:
  std::string file_, text_;
  size_t count_ = 0;
};

std::string Extra(const LabelRow& row, const char* name) {
  const auto it = row.extras.find(name);
  return it == row.extras.end() ? std::string() : it->second;
}

// "pass->catch@150>r12@162" → kind pass->catch at frame 150, partner r12 at frame 162. The kind
// may hold '>' itself: the partner follows the last one.
std::optional<RowRelation> ParseRelation(const std::string& text) {
  const size_t arrow = text.rfind('>');
  if (arrow == std::string::npos || arrow == 0 || arrow + 1 == text.size()) return std::nullopt;
  RowRelation relation;
  std::string left = text.substr(0, arrow), right = text.substr(arrow + 1);
  if (const size_t at = left.rfind('@'); at != std::string::npos && at > 0) {
    relation.frame_a = ParseFrame(std::string_view(left).substr(at + 1));
    if (!relation.frame_a) return std::nullopt;
    left.resize(at);
  }
  if (const size_t at = right.rfind('@'); at != std::string::npos && at > 0) {
    relation.frame_b = ParseFrame(std::string_view(right).substr(at + 1));
    if (!relation.frame_b) return std::nullopt;
    right.resize(at);
  }
  if (left.empty() || right.empty() || left.find_first_of(" \t") != std::string::npos)
    return std::nullopt;
  relation.kind = left;
  relation.partner = right;
  return relation;
}

Result<std::vector<ParsedRow>> ParseRows(Library& library, const std::vector<LabelRow>& rows,
                                         const std::string& file_name) {
  Problems problems(file_name);
  std::vector<ParsedRow> parsed;
  std::set<std::string> names;
  std::map<int64_t, uint32_t> frames;
  for (const LabelRow& row : rows) {
    if (!frames.count(row.take_id)) {
      auto take = library.GetTake(row.take_id);
      if (!take) return take.error();
      frames[row.take_id] = take->frames;
    }
    ParsedRow p;
    p.row = &row;
    p.clip.take_id = row.take_id;
    p.clip.first = row.first;
    p.clip.end = row.end;
    p.clip.symbol = row.symbol;
    const std::string status = Extra(row, "status");
    if (!status.empty() && status != kProposed && status != kConfirmed) {
      problems.Add(row, "status is proposed or confirmed, found '" + status + "'");
    }
    if (!status.empty()) p.clip.status = status;
    if (const std::string confidence = Extra(row, "confidence"); !confidence.empty()) {
      double value = -1.0;
      const auto [end, ec] =
          std::from_chars(confidence.data(), confidence.data() + confidence.size(), value);
      if (ec != std::errc() || end != confidence.data() + confidence.size() ||
          !(value >= 0.0 && value <= 1.0)) {
        problems.Add(row, "confidence is a number in [0, 1], found '" + confidence + "'");
      } else {
        p.clip.confidence = value;
      }
    }
    if (const std::string performer = Extra(row, "performer"); !performer.empty())
      p.clip.performer = performer;
    if (const std::string tags = Extra(row, "tags"); !tags.empty()) {
      if (tags.front() == '[') {
        const auto json = nlohmann::json::parse(tags, nullptr, false);
        if (!json.is_array() ||
            !std::all_of(json.begin(), json.end(), [](const auto& t) { return t.is_string(); })) {
          problems.Add(row, "tags is a JSON array of strings or words separated by ';', found '" +
                                tags + "'");
        } else {
          for (const auto& tag : json) p.clip.tags.push_back(tag.get<std::string>());
        }
      } else {
        p.clip.tags = SplitList(tags);
      }
    }
    const std::string origin = Extra(row, "origin");
    p.clip.origin = origin.empty() ? "labels:" + file_name : origin;
    p.name = Extra(row, "id");
    if (!p.name.empty() && !names.insert(p.name).second)
      problems.Add(row, "id '" + p.name + "' names two rows");
    for (const std::string& item : SplitList(Extra(row, "events"))) {
      const size_t at = item.rfind('@');
      const auto frame = at == std::string::npos
                             ? std::nullopt
                             : ParseFrame(std::string_view(item).substr(at + 1));
      if (!frame || at == 0 || item.find_first_of(" \t") < at) {
        problems.Add(row, "an event is kind@frame (release@150), found '" + item + "'");
      } else if (*frame >= frames[row.take_id]) {
        problems.Add(row, "event " + item + ": frame " + std::to_string(*frame) +
                              " is past the end of take:" + std::to_string(row.take_id) + " (" +
                              std::to_string(frames[row.take_id]) + " frames)");
      } else {
        p.events.emplace_back(item.substr(0, at), *frame);
      }
    }
    for (const std::string& item : SplitList(Extra(row, "relations"))) {
      if (auto relation = ParseRelation(item)) {
        p.relations.push_back(*relation);
      } else {
        problems.Add(
            row, "a relation is kind>row or kind@frame>row@frame (pass->catch>r2), found '" + item +
                     "'");
      }
    }
    parsed.push_back(std::move(p));
  }
  for (const ParsedRow& p : parsed) {
    for (const RowRelation& relation : p.relations) {
      if (!names.count(relation.partner)) {
        problems.Add(*p.row,
                     "relation " + relation.kind + ": no row has id '" + relation.partner + "'");
      }
    }
  }
  MOGRA_TRY(problems.Result());
  return parsed;
}

}  // namespace

Result<LabelExport> ExportLabelRows(ClipStore& store, const ClipQuery& query) {
  auto clips = store.Find(query);
  if (!clips) return clips.error();
  std::set<int64_t> exported;
  std::map<int64_t, std::vector<const Clip*>> per_take;
  for (const Clip& clip : *clips) {
    exported.insert(clip.id);
    per_take[clip.take_id].push_back(&clip);
  }
  LabelExport out;
  std::map<int64_t, std::vector<Event>> events;
  for (const auto& [take_id, take_clips] : per_take) {
    auto found = store.EventsOf(take_id);
    if (!found) return found.error();
    for (const Event& event : *found) {
      const bool held = std::any_of(take_clips.begin(), take_clips.end(), [&](const Clip* c) {
        return event.frame >= c->first && event.frame < c->end;
      });
      out.events_outside_clips += !held;
    }
    events[take_id] = std::move(*found);
  }
  for (const Clip& clip : *clips) {
    LabelRow row;
    row.take_id = clip.take_id;
    row.first = clip.first;
    row.end = clip.end;
    row.symbol = clip.symbol;
    row.extras["status"] = clip.status;
    row.extras["id"] = "clip:" + std::to_string(clip.id);
    if (clip.confidence) row.extras["confidence"] = ExactNumber(*clip.confidence);
    if (clip.performer) row.extras["performer"] = *clip.performer;
    if (!clip.tags.empty()) row.extras["tags"] = nlohmann::json(clip.tags).dump();
    if (clip.origin) row.extras["origin"] = *clip.origin;
    std::string items;
    for (const Event& event : events[clip.take_id]) {
      if (event.frame < clip.first || event.frame >= clip.end) continue;
      items += (items.empty() ? "" : ";") + event.kind + "@" + std::to_string(event.frame);
      ++out.events_written;
    }
    if (!items.empty()) row.extras["events"] = items;
    auto relations = store.RelationsOf(clip.id);
    if (!relations) return relations.error();
    items.clear();
    for (const Relation& relation : *relations) {
      if (relation.clip_a != clip.id) continue;
      if (!exported.count(relation.clip_b)) {
        ++out.relations_left_out;
        continue;
      }
      std::optional<uint32_t> frame_a = relation.frame_a, frame_b = relation.frame_b;
      for (auto [event, frame] :
           {std::pair{relation.event_a, &frame_a}, std::pair{relation.event_b, &frame_b}}) {
        if (*frame || !event) continue;
        if (auto found = store.GetEvent(*event)) *frame = found->frame;
      }
      std::string item = relation.kind + (frame_a ? "@" + std::to_string(*frame_a) : "");
      item += ">clip:" + std::to_string(relation.clip_b) +
              (frame_b ? "@" + std::to_string(*frame_b) : "");
      items += (items.empty() ? "" : ";") + item;
      ++out.relations_written;
    }
    if (!items.empty()) row.extras["relations"] = items;
    out.rows.push_back(std::move(row));
  }
  return out;
}

Result<LabelApplyReport> ApplyLabelRows(ClipStore& store, const std::vector<LabelRow>& rows,
                                        const std::string& file_name, SegmentMode mode,
                                        const std::string& command) {
  auto parsed = ParseRows(store.library(), rows, file_name);
  if (!parsed) return parsed.error();
  auto open = store.BeginCommand(command);
  if (!open) return open.error();
  LabelApplyReport report;
  std::map<int64_t, std::vector<NewClip>> per_take;
  for (const ParsedRow& p : *parsed) per_take[p.clip.take_id].push_back(p.clip);
  for (const auto& [take_id, clips] : per_take) {
    auto result = store.ReplaceProposed(take_id, clips, command, mode);
    if (!result) return result.error();
    report.clips += *result;
  }
  report.takes = per_take.size();
  for (const ParsedRow& p : *parsed) {
    for (const auto& [kind, frame] : p.events) {
      auto event = store.AddEvent(p.clip.take_id, frame, kind, "labels:" + file_name);
      if (event) {
        ++report.events_added;
      } else if (event.error().code == ErrorCode::kAlreadyExists) {
        ++report.events_present;
      } else {
        return event.error();
      }
    }
  }
  // Each row's clip as it is now (added, updated or already there; none when it was skipped).
  std::vector<std::optional<int64_t>> clip_of(parsed->size());
  std::map<std::string, size_t> row_named;
  for (size_t i = 0; i < parsed->size(); ++i) {
    const ParsedRow& p = (*parsed)[i];
    if (!p.name.empty()) row_named[p.name] = i;
    ClipQuery query;
    query.take_id = p.clip.take_id;
    query.symbol = p.clip.symbol;
    auto clips = store.Find(query);
    if (!clips) return clips.error();
    const auto same = std::find_if(clips->begin(), clips->end(), [&](const Clip& c) {
      return c.first == p.clip.first && c.end == p.clip.end;
    });
    if (same != clips->end()) clip_of[i] = same->id;
  }
  for (size_t i = 0; i < parsed->size(); ++i) {
    const ParsedRow& p = (*parsed)[i];
    for (const RowRelation& relation : p.relations) {
      const auto a = clip_of[i], b = clip_of[row_named.at(relation.partner)];
      if (!a || !b) {
        ++report.relations_skipped;
        continue;
      }
      auto stored = RelateClips(store, {*a, *b, relation.kind, relation.frame_a, relation.frame_b});
      if (stored) {
        ++report.relations_added;
      } else if (stored.error().code == ErrorCode::kAlreadyExists) {
        ++report.relations_present;
      } else {
        return MakeError(stored.error().code, file_name + ":" + std::to_string(p.row->line) +
                                                  ": relation " + relation.kind + ": " +
                                                  stored.error().message);
      }
    }
  }
  MOGRA_TRY(open->Commit());
  return report;
}

}  // namespace mogra
