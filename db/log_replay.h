// Replaying the annotation log against the catalog: the log is the history of every clip, event
// and relation, and of every take's metadata once it has been edited, so the latest state it
// records for each of them must be that row now (or its absence, after a delete), and no clip,
// event or relation may exist that the log never saw. `mogra check` runs it;
// a crash or a lost write that left the tables and the log disagreeing shows up here.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/result.h"
#include "db/sqlite.h"

namespace mogra {

struct LogReplayResult {
  size_t entities = 0;              // entities the log mentions
  size_t mismatches = 0;            // all of them, however many are listed
  std::vector<std::string> listed;  // "clip:12: …", the first max_listed
};

Result<LogReplayResult> ReplayAnnotationLog(sql::Connection& db, size_t max_listed = 20);

}  // namespace mogra
