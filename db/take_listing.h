// The take browser's listing: takes with their labelling status, filtered, searched, sorted and
// paged in SQL, with the counts per status and per (session, performer) group that a browser
// shows beside the list. One function for every front end: `mogra takes` (its filters and
// --json), the annotator's GET /api/takes, /api/takes/browse and /api/takes/next, and the bench.
//
// A take's status is one of three, from its clips:
//   unlabelled  no clip at all (nothing to review: segment it or label it by hand)
//   proposed    at least one clip still proposed (a person has to review it)
//   confirmed   every clip confirmed (and at least one)
// and, orthogonally, with a grammar, `parses`: whether the action string of its confirmed clips
// (db/take_actions.h: by first frame, then id) is a sentence of the grammar (g_parse). "invalid"
// is a confirmed take (every clip confirmed) that does not parse: a take still under review is
// not judged yet. The grammar's requirements on events and relations are checked per take by the
// validation panel (`ValidateClips`), not here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "db/library.h"
#include "grammars/earley.h"

namespace mogra {

// "unlabelled", "proposed", "confirmed" (kProposed and kConfirmed name clip statuses).
enum class TakeStatus { kUnlabelled, kToReview, kAllConfirmed };
const char* TakeStatusName(TakeStatus status);  // "unlabelled", "proposed", "confirmed"

// A status filter: any of the three statuses, and "invalid" (confirmed takes that do not parse).
struct TakeStatusFilter {
  bool unlabelled = false, proposed = false, confirmed = false, invalid = false;
  bool any() const { return unlabelled || proposed || confirmed || invalid; }
};
// "unlabelled,proposed" (comma-separated, any order; "todo" = unlabelled,proposed), or an error
// naming the word that is none of them.
Result<TakeStatusFilter> ParseTakeStatusFilter(std::string_view text);

enum class TakeSort { kId, kName, kSession, kFrames, kDate };
// "id", "name", "session" (session, performer, name), "frames", "date"; a leading '-' sorts
// descending. nullopt for another word.
struct TakeOrder {
  TakeSort key = TakeSort::kId;
  bool descending = false;
};
std::optional<TakeOrder> ParseTakeOrder(std::string_view text);

struct TakeListQuery {
  // Words that must each appear (case-insensitive, ASCII) in the take's name, source path,
  // session or performer, or "take:N" / "N" for that take.
  std::string search;
  // Exact group; a present empty string means "none" (takes with no session / performer).
  std::optional<std::string> session, performer;
  TakeStatusFilter status;  // none set: every status
  TakeOrder order;
  size_t offset = 0;
  size_t limit = 0;  // 0: every row from offset
};

struct TakeStatusCounts {
  size_t unlabelled = 0, proposed = 0, confirmed = 0;
  size_t invalid = 0;  // among the confirmed takes (0 without a grammar)
  size_t total() const { return unlabelled + proposed + confirmed; }
};

struct TakeListRow {
  TakeRecord take;
  TakeStatus status = TakeStatus::kUnlabelled;
  size_t clips = 0, confirmed = 0;
  std::optional<bool> parses;  // nullopt: no grammar, or no confirmed clip
};

struct TakeGroup {
  std::optional<std::string> session, performer;
  TakeStatusCounts counts;
};

struct TakeListPage {
  size_t total = 0;  // rows matching every filter (the page is [offset, offset + limit) of them)
  std::vector<TakeListRow> rows;
  // Over the takes that match the search and the group (not the status filter): what each status
  // button of a browser would show.
  TakeStatusCounts counts;
  // Every (session, performer) pair among the takes that match the search and the status filter
  // (not the group), by session then performer, no session last.
  std::vector<TakeGroup> groups;
};

// `parser` (may be null: no grammar) decides `parses` and the "invalid" filter and count.
Result<TakeListPage> ListTakePage(Library& library, const TakeListQuery& query,
                                  EarleyParser* parser);

// The take after (direction > 0) or before `from` in the query's order (search and group
// filters applied, offset and limit ignored) whose status matches `wanted`, wrapping around the
// end; `from` itself only when it is the only match. nullopt when no take matches. `from` need
// not match the filters (it is placed where the order puts it).
Result<std::optional<TakeListRow>> FindNextTake(Library& library, const TakeListQuery& query,
                                                const TakeStatusFilter& wanted, int64_t from,
                                                int direction, EarleyParser* parser);

// Where take `take_id` is in the query's list (every filter, offset and limit ignored): the number
// of matching takes before it, or nullopt when it does not match the filters (or does not exist).
Result<std::optional<size_t>> TakeListPosition(Library& library, const TakeListQuery& query,
                                               int64_t take_id, EarleyParser* parser);

}  // namespace mogra
