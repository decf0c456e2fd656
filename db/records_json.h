// The JSON forms of the catalog's rows (takes, clips, events, relations): one vocabulary for every
// `--json` output and the HTTP API (docs/json.md). Every row carries its own number "id" (an
// integer) and its reference "ref" ("clip:12"); a field that names another record holds that
// record's reference string ("take": "take:3", "clip_a": "clip:6"); input accepts the reference
// or the bare number. Ranges are [first, end) frames, lengths metres, angles radians.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "db/clips.h"
#include "db/import.h"
#include "db/library.h"
#include "db/take_listing.h"

namespace mogra {

// "take:3", "clip:12", "event:4", "relation:2".
std::string RecordRef(std::string_view kind, int64_t id);

// A reference read as input: "kind:N", "N", or the integer N (N >= 1); nullopt otherwise (another
// kind's reference, a fraction, zero, …).
std::optional<int64_t> RefFromJson(const nlohmann::json& value, std::string_view kind);

// Frames per second for people and plots, to 6 significant digits: a 0.0083333 s frame time is
// 120.00048… fps, given as 120. frame_time stays exact; compute with it.
double RoundedFps(double frame_time);

nlohmann::json TakeJson(const TakeRecord& take);
// `mogra import --json` and Python's import report: counts, then one entry per file (path,
// outcome imported/unchanged/failed/skipped, takes, bytes, frames, error and warnings when any).
const char* ImportOutcomeName(ImportOutcome outcome);
nlohmann::json ImportReportJson(const ImportReport& report);
// A take of the take browser (db/take_listing.h): TakeJson and its labelling, "status"
// ("unlabelled", "proposed", "confirmed"), "clips", "confirmed_clips", "parses" (true, false, or
// null: no grammar, or nothing confirmed).
nlohmann::json TakeListRowJson(const TakeListRow& row);
// {"unlabelled", "proposed", "confirmed", "invalid", "total"}.
nlohmann::json TakeStatusCountsJson(const TakeStatusCounts& counts);
// {"total", "offset", "limit", "takes": [rows], "counts", "groups": [{"session", "performer",
// "counts"}]}.
nlohmann::json TakeListPageJson(const TakeListPage& page, size_t offset, size_t limit);
// "performer" is the clip's own or its take's; "performer_from" says which ("clip", "take", null).
nlohmann::json ClipJson(const Clip& clip);
nlohmann::json EventJson(const Event& event);
// rel_heading in radians, rel_heading_deg the same in degrees.
nlohmann::json RelationJson(const Relation& relation);

}  // namespace mogra
