#include "db/take_metadata.h"

#include <algorithm>
#include <map>
#include <unordered_map>

#include "core/csv_reader.h"
#include "core/text.h"
#include "core/utf8.h"
#include "db/annotation_log.h"

namespace mogra {
namespace {

using csv::CsvField;
using csv::Describe;

constexpr size_t kMaxShown = 20;        // problems listed before "... and N more"
constexpr size_t kMaxValueBytes = 200;  // a performer's or session's name

// Every problem of the file, in file order; one error naming them all.
class Problems {
 public:
  Problems(std::string_view text, std::string_view file) : lines_(text), file_(file) {}
  std::string Where(size_t at) const {
    return std::string(file_) + ":" + std::to_string(lines_.Line(at)) + ":" +
           std::to_string(lines_.Column(at)) + ": ";
  }
  size_t Line(size_t at) const { return lines_.Line(at); }
  Error Fatal(size_t at, const std::string& message) const {
    return MakeError(ErrorCode::kInvalidInput, Where(at) + message);
  }
  void Add(size_t at, const std::string& message) { list_.emplace_back(at, Where(at) + message); }
  bool empty() const { return list_.empty(); }
  Error ToError(size_t rows) {
    std::stable_sort(list_.begin(), list_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string message;
    for (size_t i = 0; i < std::min(list_.size(), kMaxShown); ++i)
      message += list_[i].second + "\n";
    if (list_.size() > kMaxShown) {
      message += "... and " + std::to_string(list_.size() - kMaxShown) + " more problems\n";
    }
    message += std::string(file_) + ": " + std::to_string(list_.size()) + " problem(s) in " +
               std::to_string(rows) + " row(s); nothing was written";
    return MakeError(ErrorCode::kInvalidInput, message);
  }

 private:
  csv::LineMap lines_;
  std::string_view file_;
  std::vector<std::pair<size_t, std::string>> list_;
};

enum Column { kTake, kFile, kPerformer, kSession, kDate, kColumnCount };
constexpr const char* kColumnNames[kColumnCount] = {"take", "file", "performer", "session", "date"};
constexpr size_t kAbsent = static_cast<size_t>(-1);

// A calendar day as YYYY-MM-DD.
bool IsIsoDate(std::string_view s) {
  if (s.size() != 10 || s[4] != '-' || s[7] != '-') return false;
  for (size_t i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  const int year = std::stoi(std::string(s.substr(0, 4)));
  const int month = std::stoi(std::string(s.substr(5, 2)));
  const int day = std::stoi(std::string(s.substr(8, 2)));
  if (month < 1 || month > 12 || day < 1) return false;
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  return day <= kDays[month - 1] + (month == 2 && leap ? 1 : 0);
}

// What a name cell may hold: printable, valid UTF-8, not too long.
std::optional<std::string> NameProblem(std::string_view value) {
  if (value.size() > kMaxValueBytes) {
    return "at most " + std::to_string(kMaxValueBytes) + " bytes, found " +
           std::to_string(value.size());
  }
  if (ValidUtf8(value) != value) return std::string("valid UTF-8 text, found ") + Describe(value);
  if (std::any_of(value.begin(), value.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    return std::string("text without control characters or line breaks, found ") + Describe(value);
  }
  return std::nullopt;
}

struct TakeIndex {
  std::unordered_map<int64_t, const TakeRecord*> by_id;
  std::unordered_multimap<std::string, const TakeRecord*> by_name;
  std::unordered_multimap<std::string, const TakeRecord*> by_file;  // every '/'-suffix of a path
};

TakeIndex IndexTakes(const std::vector<TakeRecord>& takes) {
  TakeIndex index;
  for (const TakeRecord& t : takes) {
    index.by_id.emplace(t.id, &t);
    index.by_name.emplace(t.name, &t);
    const std::string& p = t.source_path;
    index.by_file.emplace(p, &t);
    for (size_t slash = p.find('/'); slash != std::string::npos; slash = p.find('/', slash + 1)) {
      if (slash + 1 < p.size()) index.by_file.emplace(p.substr(slash + 1), &t);
    }
  }
  return index;
}

// The takes a row names, or the problem.
std::variant<std::vector<const TakeRecord*>, std::string> ResolveTakes(const TakeIndex& index,
                                                                       bool by_file,
                                                                       const std::string& value) {
  if (value.empty()) return std::string("a take, found an empty cell");
  std::vector<const TakeRecord*> found;
  if (!by_file) {
    const bool digits =
        std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (auto id = ParseTakeRef(value); id && (digits || value.rfind("take:", 0) == 0)) {
      auto it = index.by_id.find(*id);
      if (it == index.by_id.end()) return "an existing take, found " + Describe(value);
      return std::vector<const TakeRecord*>{it->second};
    }
    auto [first, last] = index.by_name.equal_range(value);
    for (auto it = first; it != last; ++it) found.push_back(it->second);
    if (found.empty()) return "a take's reference (take:N) or name, found " + Describe(value);
    if (found.size() > 1) {
      std::sort(found.begin(), found.end(),
                [](const TakeRecord* a, const TakeRecord* b) { return a->id < b->id; });
      return std::to_string(found.size()) + " takes are named " + Describe(value) +
             " (take:" + std::to_string(found[0]->id) + ", take:" + std::to_string(found[1]->id) +
             "…): name it by take:N, or use a file column";
    }
    return found;
  }
  auto [first, last] = index.by_file.equal_range(value);
  for (auto it = first; it != last; ++it) found.push_back(it->second);
  if (found.empty()) return "a source file of a take, found " + Describe(value);
  std::sort(found.begin(), found.end(),
            [](const TakeRecord* a, const TakeRecord* b) { return a->id < b->id; });
  found.erase(std::unique(found.begin(), found.end()), found.end());
  for (const TakeRecord* t : found) {
    if (t->source_path != found[0]->source_path) {
      return "one source file, found " + Describe(value) + " at the end of '" +
             found[0]->source_path + "' and '" + t->source_path + "' (give more of the path)";
    }
  }
  return found;
}

}  // namespace

const char* TakeFieldName(TakeField field) {
  switch (field) {
    case TakeField::kPerformer:
      return "performer";
    case TakeField::kSession:
      return "session";
    case TakeField::kDate:
      return "date";
  }
  return "performer";
}

Result<std::vector<TakeMetadataEdit>> ReadTakeMetadataCsv(Library& library, std::string_view text,
                                                          std::string_view file) {
  Problems problems(text, file);
  csv::CsvReader reader(text, [&problems](size_t at, const std::string& message) {
    return problems.Fatal(at, message);
  });
  std::vector<CsvField> fields;
  size_t at = csv::SkipBom(text);
  auto more = reader.Next(fields, at);
  if (!more) return more.error();
  const std::string expected_header =
      "a header row naming the columns take (or file) and performer, session or date";
  if (!*more) return problems.Fatal(at, "expected " + expected_header + ", found end of file");

  size_t columns[kColumnCount];
  std::fill(std::begin(columns), std::end(columns), kAbsent);
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string name = AsciiLower(fields[i].value);
    const auto known =
        static_cast<size_t>(std::find_if(std::begin(kColumnNames), std::end(kColumnNames),
                                         [&](const char* n) { return name == n; }) -
                            std::begin(kColumnNames));
    if (known == kColumnCount) {
      if (name.empty()) continue;  // a spreadsheet's unnamed padding column
      return problems.Fatal(fields[i].at,
                            "expected a column take, file, performer, session or "
                            "date, found " +
                                Describe(fields[i].value));
    }
    if (columns[known] != kAbsent) {
      return problems.Fatal(fields[i].at, "duplicate column " + Describe(fields[i].value));
    }
    columns[known] = i;
  }
  if ((columns[kTake] == kAbsent) == (columns[kFile] == kAbsent)) {
    return problems.Fatal(at, columns[kTake] == kAbsent
                                  ? "expected " + expected_header + ", found no take or file column"
                                  : std::string("expected one of the columns take and file, "
                                                "found both"));
  }
  if (columns[kPerformer] == kAbsent && columns[kSession] == kAbsent && columns[kDate] == kAbsent) {
    return problems.Fatal(
        at, "expected " + expected_header + ", found no performer, session or date column");
  }
  const bool by_file = columns[kFile] != kAbsent;
  const size_t key = by_file ? columns[kFile] : columns[kTake];

  auto takes = library.ListTakes();
  if (!takes) return takes.error();
  const TakeIndex index = IndexTakes(*takes);

  std::vector<TakeMetadataEdit> edits;
  // (take, field) → the edit that set it, to catch two rows that disagree.
  std::map<std::pair<int64_t, TakeField>, size_t> set_by;
  size_t rows = 0;
  for (;;) {
    more = reader.Next(fields, at);
    if (!more) return more.error();
    if (!*more) break;
    ++rows;
    if (key >= fields.size()) {
      problems.Add(at, "expected a " + std::string(by_file ? "file" : "take") + " in column " +
                           std::to_string(key + 1) + ", found " + std::to_string(fields.size()) +
                           " field(s)");
      continue;
    }
    auto resolved = ResolveTakes(index, by_file, fields[key].value);
    if (auto* problem = std::get_if<std::string>(&resolved)) {
      problems.Add(fields[key].at, "expected " + *problem);
      continue;
    }
    for (Column column : {kPerformer, kSession, kDate}) {
      const size_t c = columns[column];
      if (c == kAbsent || c >= fields.size() || fields[c].value.empty()) continue;
      const CsvField& cell = fields[c];
      const auto field = static_cast<TakeField>(column - kPerformer);
      if (column == kDate && !IsIsoDate(cell.value)) {
        problems.Add(cell.at,
                     "expected a date YYYY-MM-DD (a calendar day), found " + Describe(cell.value));
        continue;
      }
      if (auto problem = NameProblem(cell.value)) {
        problems.Add(cell.at, std::string("expected a ") + TakeFieldName(field) + ": " + *problem);
        continue;
      }
      for (const TakeRecord* take : std::get<0>(resolved)) {
        const size_t line = problems.Line(at);
        auto [it, inserted] = set_by.try_emplace({take->id, field}, edits.size());
        if (!inserted) {
          const TakeMetadataEdit& earlier = edits[it->second];
          if (earlier.value != cell.value) {
            problems.Add(cell.at, "expected the " + std::string(TakeFieldName(field)) +
                                      " of take:" + std::to_string(take->id) + " set by line " +
                                      std::to_string(earlier.line) + " (" +
                                      Describe(earlier.value) + "), found " + Describe(cell.value));
          }
          continue;
        }
        edits.push_back({take->id, field, cell.value, line});
      }
    }
  }
  if (!problems.empty()) return problems.ToError(rows);
  return edits;
}

Result<TakeMetadataReport> ApplyTakeMetadata(Library& library,
                                             const std::vector<TakeMetadataEdit>& edits,
                                             bool dry_run, const std::string& who,
                                             const std::string& command) {
  TakeMetadataReport report;
  report.edits = edits.size();
  sql::Connection& db = library.connection();
  // Read and write in one transaction, so that what is reported as "before" is what was replaced.
  auto transaction = sql::Transaction::Begin(db);
  if (!transaction) return transaction.error();
  std::optional<EditBatch> batch;
  if (!dry_run) {
    auto begun = EditBatch::Begin(db, who, command);
    if (!begun) return begun.error();
    batch = *begun;
  }
  std::vector<TakeMetadataEdit> sorted = edits;
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.take_id != b.take_id ? a.take_id < b.take_id : a.field < b.field;
  });
  static constexpr const char* kUpdates[] = {"UPDATE takes SET performer = ? WHERE id = ?",
                                             "UPDATE takes SET session = ? WHERE id = ?",
                                             "UPDATE takes SET date = ? WHERE id = ?"};
  std::optional<TakeRecord> take;
  std::optional<std::string> logged_before;  // the current take's row before its first change
  // Logs the current take once all of its fields are written.
  auto log_take = [&]() -> Status {
    if (!batch || !logged_before) return Status::Ok();
    MOGRA_TRY(batch->LogUpdate(Entity::kTake, take->id, *logged_before));
    logged_before.reset();
    return Status::Ok();
  };
  int64_t last_changed = 0;
  for (const TakeMetadataEdit& edit : sorted) {
    if (!take || take->id != edit.take_id) {
      MOGRA_TRY(log_take());
      auto record = library.GetTake(edit.take_id);
      if (!record) return record.error();
      take = std::move(*record);
      ++report.takes_named;
    }
    std::optional<std::string>& current = edit.field == TakeField::kPerformer ? take->performer
                                          : edit.field == TakeField::kSession ? take->session
                                                                              : take->date;
    if (current == edit.value) continue;
    report.changes.push_back({take->id, take->name, edit.field, current, edit.value});
    if (last_changed != take->id) ++report.takes_changed;
    last_changed = take->id;
    current = edit.value;
    if (dry_run) continue;
    if (!logged_before) {
      auto before = batch->Snapshot(Entity::kTake, take->id);
      if (!before) return before.error();
      logged_before = std::move(*before);
    }
    auto update = db.Prepare(kUpdates[static_cast<int>(edit.field)]);
    if (!update) return update.error();
    MOGRA_TRY(update->Bind(1, edit.value).Bind(2, edit.take_id).Run());
  }
  MOGRA_TRY(log_take());
  if (dry_run || report.changes.empty()) return report;  // the transaction rolls back
  MOGRA_TRY(transaction->Commit());
  report.written = true;
  return report;
}

}  // namespace mogra
