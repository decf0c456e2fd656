// The take browser's routes: GET /api/takes (every take matching the filters, as an array),
// /api/takes/browse (one page with the status and group counts) and /api/takes/next (the next
// take to label). All three read the same query (db/take_listing.h):
//   q          words the name, source path, session or performer must hold; or take:N
//   session, performer   one group (present and empty: takes with none)
//   status     unlabelled, proposed, confirmed, invalid, todo (comma-separated)
//   sort       id, name, session, frames, date (-KEY: descending)
//   offset, limit        the page (browse: limit 1 to 1000, default 100; around=take:N: the
//                        page that holds take N, with its "index")
#include <string>
#include <tuple>

#include "annotate/server/server_impl.h"
#include "db/take_listing.h"

namespace mogra {

using namespace annotate_http;

namespace {

constexpr int64_t kMaxPage = 1000;
constexpr int64_t kDefaultPage = 100;

std::variant<TakeListQuery, HttpError> ReadTakeListQuery(const httplib::Request& req,
                                                         const char* status_key) {
  TakeListQuery query;
  if (req.has_param("q")) query.search = req.get_param_value("q");
  if (req.has_param("session")) query.session = req.get_param_value("session");
  if (req.has_param("performer")) query.performer = req.get_param_value("performer");
  if (req.has_param(status_key)) {
    auto status = ParseTakeStatusFilter(req.get_param_value(status_key));
    if (!status) return HttpError{400, status.error().message};
    query.status = *status;
  }
  if (req.has_param("sort")) {
    auto order = ParseTakeOrder(req.get_param_value("sort"));
    if (!order) {
      return HttpError{400, "sort must be id, name, session, frames or date (-KEY: descending)"};
    }
    query.order = *order;
  }
  for (auto [key, out, max] : {std::tuple{"offset", &query.offset, int64_t{1} << 40},
                               std::tuple{"limit", &query.limit, kMaxPage}}) {
    if (!req.has_param(key)) continue;
    auto v = ParseInt(req.get_param_value(key));
    if (!v || *v < 0 || *v > max) {
      return HttpError{
          400, std::string(key) + " must be an integer in [0, " + std::to_string(max) + "]"};
    }
    *out = static_cast<size_t>(*v);
  }
  return query;
}

}  // namespace

void AnnotateServer::Impl::TakeListRoutes() {
  // Backwards compatible: without parameters, every take, in id order.
  http.Get("/api/takes", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto query = ReadTakeListQuery(req, "status");
      if (auto* e = std::get_if<HttpError>(&query)) return *e;
      auto page = ListTakePage(library, std::get<TakeListQuery>(query), parser.get());
      if (!page) return FromError(page.error());
      json out = json::array();
      for (const TakeListRow& row : page->rows) out.push_back(TakeListRowJson(row));
      return out;
    });
  });
  http.Get("/api/takes/browse", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto parsed = ReadTakeListQuery(req, "status");
      if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
      TakeListQuery& query = std::get<TakeListQuery>(parsed);
      if (!req.has_param("limit")) query.limit = kDefaultPage;
      if (query.limit == 0) return HttpError{400, "limit must be an integer in [1, 1000]"};
      // ?around=take:N: the page that holds take N, and its index in the list (null when the
      // filters hide it: then the page at offset).
      std::optional<size_t> index;
      if (req.has_param("around")) {
        auto id = ParseTakeRef(req.get_param_value("around"));
        if (!id) return HttpError{400, "around must be a take reference (take:N or N)"};
        auto position = TakeListPosition(library, query, *id, parser.get());
        if (!position) return FromError(position.error());
        index = *position;
        if (index) query.offset = *index - *index % query.limit;
      }
      auto page = ListTakePage(library, query, parser.get());
      if (!page) return FromError(page.error());
      json out = TakeListPageJson(*page, query.offset, query.limit);
      if (req.has_param("around")) out["index"] = index ? json(*index) : json();
      return out;
    });
  });
  // ?from=take:N&direction=1|-1&want=todo (default: unlabelled or proposed), with the list's
  // q, session, performer, status and sort: {"take": row, "index": its place in the list (null
  // when the list's status filter hides it)}, or {"take": null} when no take matches.
  http.Get("/api/takes/next", [this](const httplib::Request& req, httplib::Response& res) {
    Handle(res, [&]() -> Reply {
      auto parsed = ReadTakeListQuery(req, "status");
      if (auto* e = std::get_if<HttpError>(&parsed)) return *e;
      TakeStatusFilter want{true, true, false, false};
      if (req.has_param("want")) {
        auto status = ParseTakeStatusFilter(req.get_param_value("want"));
        if (!status) return HttpError{400, status.error().message};
        if (status->any()) want = *status;
      }
      int64_t from = 0;
      if (req.has_param("from")) {
        auto id = ParseTakeRef(req.get_param_value("from"));
        if (!id) return HttpError{400, "from must be a take reference (take:N or N)"};
        from = *id;
      }
      int direction = 1;
      if (req.has_param("direction")) {
        const std::string d = req.get_param_value("direction");
        if (d != "1" && d != "-1") return HttpError{400, "direction must be 1 or -1"};
        direction = d == "1" ? 1 : -1;
      }
      const TakeListQuery& query = std::get<TakeListQuery>(parsed);
      auto next = FindNextTake(library, query, want, from, direction, parser.get());
      if (!next) return FromError(next.error());
      if (!*next) return json{{"take", json()}, {"index", json()}};
      auto index = TakeListPosition(library, query, (*next)->take.id, parser.get());
      if (!index) return FromError(index.error());
      return json{{"take", TakeListRowJson(**next)}, {"index", *index ? json(**index) : json()}};
    });
  });
}

}  // namespace mogra
