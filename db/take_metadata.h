// A capture session's metadata (performer, session, capture date) set on many takes at once from
// a CSV file: `mogra takes meta FILE.csv`.
//
// The file: a header row, then one row per take (core/csv_reader.h: RFC 4180, any column order,
// header names matched case-insensitively).
//   take       the take: "take:12", "12", or its name (a name several takes share is ambiguous)
//   file       or the source file instead: its path as imported, or its end after a '/'
//              ("walk_01.bvh", "s3/walk_01.bvh"); every take of that one file (a file with
//              several ROOTs holds several takes)
//   performer, session, date   at least one of them; date is YYYY-MM-DD (a calendar day)
// An empty cell leaves that field as it is. Exactly one of take and file. Every row is checked
// before anything is written: any problem (an unknown column, a take that does not exist, a
// malformed date, two rows that disagree about one take) is reported as file:line:column: what
// was expected, what was found, and nothing is written. Then every change is one transaction.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "db/library.h"

namespace mogra {

enum class TakeField { kPerformer, kSession, kDate };
const char* TakeFieldName(TakeField field);  // "performer", "session", "date"

// One field of one take set by one row.
struct TakeMetadataEdit {
  int64_t take_id = 0;
  TakeField field = TakeField::kPerformer;
  std::string value;
  size_t line = 0;  // of the row in the file
};

// Reads and checks `text` (named `file` in messages) against the library's takes.
Result<std::vector<TakeMetadataEdit>> ReadTakeMetadataCsv(Library& library, std::string_view text,
                                                          std::string_view file);

struct TakeMetadataChange {
  int64_t take_id = 0;
  std::string take_name;
  TakeField field = TakeField::kPerformer;
  std::optional<std::string> before;
  std::string after;
};

struct TakeMetadataReport {
  size_t edits = 0;        // fields the file sets
  size_t takes_named = 0;  // distinct takes it names
  size_t takes_changed = 0;
  std::vector<TakeMetadataChange> changes;  // fields whose value changed, by take then field
  bool written = false;                     // false for a dry run (and when nothing changed)
};

// Applies the edits in one transaction (nothing when `dry_run`): what changed, before → after.
// The change is one batch of the annotation log (db/annotation_log.h), by `who`, named
// `command`: one entry per take it changed, so `mogra undo` reverts the whole file and `mogra
// check` replays it.
Result<TakeMetadataReport> ApplyTakeMetadata(Library& library,
                                             const std::vector<TakeMetadataEdit>& edits,
                                             bool dry_run, const std::string& who,
                                             const std::string& command);

}  // namespace mogra
