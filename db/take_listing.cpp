#include "db/take_listing.h"

#include <algorithm>
#include <cctype>
#include <string>
#include <unordered_map>
#include <variant>

#include "core/text.h"

namespace mogra {
namespace {

// Separates the symbols of an action string inside SQL (no symbol holds a control character).
constexpr char kSymbolSeparator = '\x1f';

// The takes with their status and the columns the filters and orders read: every query below
// selects from this. The clip counts are correlated lookups in clips_by_take_status (cheaper than
// grouping every clip and joining), computed once per take (MATERIALIZED: the status reads them
// twice); `parses` calls mogra_parses (registered for the query's lifetime) only for takes with
// confirmed clips, and only where a query reads it.
std::string ListedSql(bool with_grammar) {
  std::string parses =
      with_grammar
          ? "CASE WHEN confirmed_count > 0 THEN mogra_parses((SELECT group_concat(symbol, "
            "char(31)) FROM (SELECT k.symbol FROM clips k WHERE k.take_id = counted.id AND "
            "k.status = 'confirmed' ORDER BY k.first_frame, k.id))) END"
          : "NULL";
  return "WITH counted AS MATERIALIZED (SELECT t.id, t.name, t.source_path, t.session, "
         "t.performer, t.date, t.frames, (SELECT count(*) FROM clips c WHERE c.take_id = t.id) "
         "AS clip_count, (SELECT count(*) FROM clips c WHERE c.take_id = t.id AND c.status = "
         "'confirmed') AS confirmed_count FROM takes t), listed AS (SELECT *, CASE WHEN "
         "clip_count = 0 THEN 0 WHEN confirmed_count < clip_count THEN 1 ELSE 2 END AS status, " +
         parses + " AS parses FROM counted) ";
}

// The rows of takes `ids` (at most kMaxIds), in that order.
constexpr size_t kMaxIds = 1000;

using Binding = std::variant<int64_t, std::string>;

// A WHERE clause and its parameters, built up condition by condition.
struct Where {
  std::vector<std::string> conditions;
  std::vector<Binding> bindings;
  std::string Sql() const {
    std::string sql;
    for (const std::string& c : conditions) sql += (sql.empty() ? " WHERE " : " AND ") + c;
    return sql;
  }
};

void AddSearch(const std::string& search, Where& where) {
  size_t i = 0;
  while (i < search.size()) {
    while (i < search.size() && std::isspace(static_cast<unsigned char>(search[i]))) ++i;
    size_t j = i;
    while (j < search.size() && !std::isspace(static_cast<unsigned char>(search[j]))) ++j;
    if (j == i) break;
    const std::string word = AsciiLower(search.substr(i, j - i));
    i = j;
    std::string condition =
        "(instr(lower(name), ?) OR instr(lower(source_path), ?) OR "
        "instr(lower(coalesce(session, '')), ?) OR instr(lower(coalesce(performer, '')), ?)";
    for (int k = 0; k < 4; ++k) where.bindings.emplace_back(word);
    if (auto id = ParseTakeRef(word)) {
      condition += " OR id = ?";
      where.bindings.emplace_back(*id);
    }
    where.conditions.push_back(condition + ")");
  }
}

void AddGroup(const char* column, const std::optional<std::string>& value, Where& where) {
  if (!value) return;
  if (value->empty()) {
    where.conditions.push_back(std::string(column) + " IS NULL");
    return;
  }
  where.conditions.push_back(std::string(column) + " = ?");
  where.bindings.emplace_back(*value);
}

void AddStatus(const TakeStatusFilter& status, Where& where) {
  if (!status.any()) return;
  std::vector<std::string> any;
  if (status.unlabelled) any.emplace_back("status = 0");
  if (status.proposed) any.emplace_back("status = 1");
  if (status.confirmed) any.emplace_back("status = 2");
  if (status.invalid) any.emplace_back("(status = 2 AND parses = 0)");
  std::string condition;
  for (const std::string& a : any) condition += (condition.empty() ? "(" : " OR ") + a;
  where.conditions.push_back(condition + ")");
}

// The order's key, as the list of expressions ORDER BY and a row-value comparison share (NULL
// sessions, performers and dates after the others, the id last so that the order is total).
std::vector<std::string> OrderKeys(TakeSort key) {
  switch (key) {
    case TakeSort::kId:
      return {"id"};
    case TakeSort::kName:
      return {"name", "id"};
    case TakeSort::kSession:
      return {"session IS NULL",
              "coalesce(session, '')",
              "performer IS NULL",
              "coalesce(performer, '')",
              "name",
              "id"};
    case TakeSort::kFrames:
      return {"frames", "id"};
    case TakeSort::kDate:
      return {"date IS NULL", "coalesce(date, '')", "id"};
  }
  return {"id"};
}

std::string Join(const std::vector<std::string>& keys, const char* suffix) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k + suffix;
  return out;
}

std::string OrderBySql(const TakeOrder& order) {
  return " ORDER BY " + Join(OrderKeys(order.key), order.descending ? " DESC" : "");
}

void BindAll(sql::Statement& statement, const std::vector<Binding>& bindings, int first = 1) {
  int index = first;
  for (const Binding& b : bindings) {
    if (const auto* i = std::get_if<int64_t>(&b)) {
      statement.Bind(index++, *i);
    } else {
      statement.Bind(index++, std::get<std::string>(b));
    }
  }
}

// mogra_parses(actions) for the lifetime of one listing: 1 when the symbols separated by
// kSymbolSeparator are a sentence of the parser's grammar, memoised per string (a session's
// takes share a handful of action strings).
// Nothing without a parser (ListedSql does not call it then).
Status RegisterParses(sql::Connection& db, EarleyParser* parser, sql::ScalarFunction& out) {
  if (!parser) return Status::Ok();
  auto memo = std::make_shared<std::unordered_map<std::string, bool>>();
  auto symbols = std::make_shared<std::vector<SymbolId>>();
  auto registered = sql::ScalarFunction::Register(
      db, "mogra_parses", [parser, memo, symbols](std::string_view actions) -> int64_t {
        auto [it, inserted] = memo->try_emplace(std::string(actions), false);
        if (!inserted) return it->second;
        const Grammar& grammar = parser->grammar();
        symbols->clear();
        bool known = true;
        for (size_t i = 0; i <= actions.size() && known;) {
          size_t j = actions.find(kSymbolSeparator, i);
          if (j == std::string_view::npos) j = actions.size();
          const SymbolId id = grammar.find_symbol(std::string(actions.substr(i, j - i)));
          known = id != kNoSymbol && grammar.is_terminal(id);
          symbols->push_back(id);
          i = j + 1;
        }
        it->second = known && parser->Recognize(*symbols);
        return it->second;
      });
  if (!registered) return registered.error();
  out = std::move(*registered);
  return Status::Ok();
}

// The query's search, and its group and status filters when asked for.
Where ListWhere(const TakeListQuery& query, bool group, const TakeStatusFilter* status) {
  Where where;
  AddSearch(query.search, where);
  if (group) {
    AddGroup("session", query.session, where);
    AddGroup("performer", query.performer, where);
  }
  if (status) AddStatus(*status, where);
  return where;
}

// " WHERE " or " AND ": what joins one more condition to `where`.
const char* AndWord(const Where& where) {
  return where.conditions.empty() ? " WHERE " : " AND ";
}

constexpr int kRowColumns = 24;  // TakeRecordColumns()

TakeListRow ReadListRow(const sql::Statement& row) {
  TakeListRow out;
  out.take = ReadTakeRecord(row, 0);
  out.status = static_cast<TakeStatus>(row.Int(kRowColumns + 2));
  out.clips = static_cast<size_t>(row.Int(kRowColumns));
  out.confirmed = static_cast<size_t>(row.Int(kRowColumns + 1));
  if (!row.IsNull(kRowColumns + 3)) out.parses = row.Int(kRowColumns + 3) != 0;
  return out;
}

void AddCount(TakeStatusCounts& counts, int64_t status, int64_t takes, int64_t invalid) {
  const auto n = static_cast<size_t>(takes);
  if (status == 0) counts.unlabelled += n;
  if (status == 1) counts.proposed += n;
  if (status == 2) counts.confirmed += n;
  counts.invalid += static_cast<size_t>(invalid);
}

// The full rows of the takes `ids` (kMaxIds at most), in the order of `ids`.
Result<std::vector<TakeListRow>> ReadRows(sql::Connection& db, const std::string& listed,
                                          const std::vector<int64_t>& ids) {
  std::vector<TakeListRow> rows;
  for (size_t start = 0; start < ids.size(); start += kMaxIds) {
    const size_t count = std::min(kMaxIds, ids.size() - start);
    std::string marks;
    for (size_t i = 0; i < count; ++i) marks += i ? ", ?" : "?";
    std::string sql = listed;
    sql += "SELECT ";
    sql += TakeRecordColumns();
    sql +=
        ", l.clip_count, l.confirmed_count, l.status, l.parses FROM listed l "
        "JOIN takes t ON t.id = l.id JOIN skeletons s ON s.id = t.skeleton_id "
        "WHERE l.id IN (";
    sql += marks;
    sql += ")";
    auto query = db.Prepare(sql);
    if (!query) return query.error();
    for (size_t i = 0; i < count; ++i) query->Bind(static_cast<int>(i) + 1, ids[start + i]);
    std::unordered_map<int64_t, TakeListRow> by_id;
    for (;;) {
      auto row = query->Step();
      if (!row) return row.error();
      if (!*row) break;
      TakeListRow read = ReadListRow(*query);
      by_id.emplace(read.take.id, std::move(read));
    }
    for (size_t i = 0; i < count; ++i) {
      auto it = by_id.find(ids[start + i]);
      if (it != by_id.end()) rows.push_back(std::move(it->second));
    }
  }
  return rows;
}

}  // namespace

const char* TakeStatusName(TakeStatus status) {
  switch (status) {
    case TakeStatus::kUnlabelled:
      return "unlabelled";
    case TakeStatus::kToReview:
      return "proposed";
    case TakeStatus::kAllConfirmed:
      return "confirmed";
  }
  return "unlabelled";
}

Result<TakeStatusFilter> ParseTakeStatusFilter(std::string_view text) {
  TakeStatusFilter filter;
  while (!text.empty()) {
    const size_t comma = text.find(',');
    std::string word = AsciiLower(std::string(text.substr(0, comma)));
    word.erase(0, word.find_first_not_of(' '));
    word.erase(word.find_last_not_of(' ') + 1);
    text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    if (word == "unlabelled" || word == "unlabeled") {
      filter.unlabelled = true;
    } else if (word == "proposed") {
      filter.proposed = true;
    } else if (word == "confirmed") {
      filter.confirmed = true;
    } else if (word == "invalid") {
      filter.invalid = true;
    } else if (word == "todo") {
      filter.unlabelled = filter.proposed = true;
    } else if (!word.empty()) {
      return MakeError(ErrorCode::kInvalidInput,
                       "unknown take status '" + word +
                           "': expected unlabelled, proposed, confirmed, invalid or todo "
                           "(comma-separated)");
    }
  }
  return filter;
}

std::optional<TakeOrder> ParseTakeOrder(std::string_view text) {
  TakeOrder order;
  if (!text.empty() && text.front() == '-') {
    order.descending = true;
    text.remove_prefix(1);
  }
  static constexpr std::pair<std::string_view, TakeSort> kKeys[] = {{"id", TakeSort::kId},
                                                                    {"name", TakeSort::kName},
                                                                    {"session", TakeSort::kSession},
                                                                    {"frames", TakeSort::kFrames},
                                                                    {"date", TakeSort::kDate}};
  for (const auto& [name, key] : kKeys) {
    if (text == name) {
      order.key = key;
      return order;
    }
  }
  return std::nullopt;
}

Result<TakeListPage> ListTakePage(Library& library, const TakeListQuery& query,
                                  EarleyParser* parser) {
  sql::Connection& db = library.connection();
  sql::ScalarFunction parses;
  MOGRA_TRY(RegisterParses(db, parser, parses));
  const std::string listed = ListedSql(parser != nullptr);
  TakeListPage page;

  // One pass over the searched takes, by (session, performer, status, invalid): the status
  // counts (the group filter applied), the groups (the status filter applied) and the total.
  const Where search = ListWhere(query, false, nullptr);
  auto grouped =
      db.Prepare(listed +
                 "SELECT session, performer, status, status = 2 AND coalesce(parses = 0, 0), "
                 "count(*) "
                 "FROM listed" +
                 search.Sql() +
                 " GROUP BY 1, 2, 3, 4 ORDER BY session IS NULL, session, performer IS "
                 "NULL, performer");
  if (!grouped) return grouped.error();
  BindAll(*grouped, search.bindings);
  const TakeStatusFilter& filter = query.status;
  for (;;) {
    auto row = grouped->Step();
    if (!row) return row.error();
    if (!*row) break;
    std::optional<std::string> session = grouped->OptionalText(0);
    std::optional<std::string> performer = grouped->OptionalText(1);
    const int64_t status = grouped->Int(2);
    const bool invalid = grouped->Int(3) != 0;
    const int64_t takes = grouped->Int(4);
    const auto in_group = [](const std::optional<std::string>& want,
                             const std::optional<std::string>& value) {
      return !want || (want->empty() ? !value : value == *want);
    };
    const bool group_matches =
        in_group(query.session, session) && in_group(query.performer, performer);
    const bool status_matches = !filter.any() || (status == 0 && filter.unlabelled) ||
                                (status == 1 && filter.proposed) ||
                                (status == 2 && filter.confirmed) || (invalid && filter.invalid);
    if (group_matches) AddCount(page.counts, status, takes, invalid ? takes : 0);
    if (group_matches && status_matches) page.total += static_cast<size_t>(takes);
    if (!status_matches) continue;
    if (page.groups.empty() || page.groups.back().session != session ||
        page.groups.back().performer != performer) {
      page.groups.push_back({std::move(session), std::move(performer), {}});
    }
    AddCount(page.groups.back().counts, status, takes, invalid ? takes : 0);
  }

  // The page: the matching takes' ids in order, then their rows.
  const Where all = ListWhere(query, true, &query.status);
  auto ids = db.Prepare(listed + "SELECT id FROM listed" + all.Sql() + OrderBySql(query.order) +
                        " LIMIT ? OFFSET ?");
  if (!ids) return ids.error();
  BindAll(*ids, all.bindings);
  const int next = static_cast<int>(all.bindings.size()) + 1;
  ids->Bind(next, query.limit == 0 ? int64_t{-1} : static_cast<int64_t>(query.limit));
  ids->Bind(next + 1, static_cast<int64_t>(query.offset));
  auto page_ids = ids->IntColumn();
  if (!page_ids) return page_ids.error();
  auto rows = ReadRows(db, listed, *page_ids);
  if (!rows) return rows.error();
  page.rows = std::move(*rows);
  return page;
}

Result<std::optional<TakeListRow>> FindNextTake(Library& library, const TakeListQuery& query,
                                                const TakeStatusFilter& wanted, int64_t from,
                                                int direction, EarleyParser* parser) {
  sql::Connection& db = library.connection();
  sql::ScalarFunction parses;
  MOGRA_TRY(RegisterParses(db, parser, parses));
  const Where where = ListWhere(query, true, &wanted);
  TakeOrder order = query.order;
  if (direction < 0) order.descending = !order.descending;
  const std::vector<std::string> keys = OrderKeys(order.key);
  const std::string tuple = "(" + Join(keys, "") + ")";
  const std::string listed = ListedSql(parser != nullptr);
  // After `from` in the order, then (wrapping around) from the start.
  for (bool wrapped : {false, true}) {
    std::string sql = listed + "SELECT id FROM listed" + where.Sql();
    if (!wrapped) {
      sql += std::string(AndWord(where)) + tuple + (order.descending ? " < " : " > ") + "(SELECT " +
             Join(keys, "") + " FROM listed WHERE id = ?)";
    }
    sql += OrderBySql(order) + " LIMIT 1";
    auto statement = db.Prepare(sql);
    if (!statement) return statement.error();
    BindAll(*statement, where.bindings);
    if (!wrapped) statement->Bind(static_cast<int>(where.bindings.size()) + 1, from);
    auto id = statement->IntColumn();
    if (!id) return id.error();
    if (id->empty()) continue;
    auto rows = ReadRows(db, listed, *id);
    if (!rows) return rows.error();
    if (!rows->empty()) return std::optional<TakeListRow>(std::move(rows->front()));
  }
  return std::optional<TakeListRow>();
}

Result<std::optional<size_t>> TakeListPosition(Library& library, const TakeListQuery& query,
                                               int64_t take_id, EarleyParser* parser) {
  sql::Connection& db = library.connection();
  sql::ScalarFunction parses;
  MOGRA_TRY(RegisterParses(db, parser, parses));
  const Where where = ListWhere(query, true, &query.status);
  const std::vector<std::string> keys = OrderKeys(query.order.key);
  const std::string tuple = "(" + Join(keys, "") + ")";
  // The take itself must match; then count the rows before it in the order.
  const std::string listed = ListedSql(parser != nullptr);
  auto matches =
      db.Prepare(listed + "SELECT count(*) FROM listed" + where.Sql() + AndWord(where) + "id = ?");
  if (!matches) return matches.error();
  BindAll(*matches, where.bindings);
  matches->Bind(static_cast<int>(where.bindings.size()) + 1, take_id);
  auto row = matches->Step();
  if (!row) return row.error();
  if (matches->Int(0) == 0) return std::optional<size_t>();
  auto before = db.Prepare(listed + "SELECT count(*) FROM listed" + where.Sql() + AndWord(where) +
                           tuple + (query.order.descending ? " > " : " < ") + "(SELECT " +
                           Join(keys, "") + " FROM listed WHERE id = ?)");
  if (!before) return before.error();
  BindAll(*before, where.bindings);
  before->Bind(static_cast<int>(where.bindings.size()) + 1, take_id);
  row = before->Step();
  if (!row) return row.error();
  return std::optional<size_t>(static_cast<size_t>(before->Int(0)));
}

}  // namespace mogra
