// Database.transitions and Database.cost_matrix: the boundary-pose transition index of
// `mogra transitions` (synth/transition_index.h), built or refreshed when stale, as the CLI does.
#include <pybind11/stl.h>

#include "db/clips.h"
#include "db/records_json.h"
#include "python/bindings.h"
#include "synth/cost_matrix.h"
#include "synth/index_store.h"
#include "synth/transition_index.h"

namespace mogra::python {
namespace {

// The database's index, fresh for its catalog revision (the caller holds the database's mutex).
Result<std::shared_ptr<const TransitionIndex>> FreshIndex(DatabaseHandle& db) {
  auto revision = db.library.CatalogRevision();
  if (!revision) return revision.error();
  if (db.index && db.index_revision == *revision) return db.index;
  auto ensured = EnsureTransitionIndex(db.library);
  if (!ensured) return ensured.error();
  db.index = std::make_shared<const TransitionIndex>(std::move(ensured->index));
  db.index_revision = *revision;
  return db.index;
}

struct Found {
  std::shared_ptr<const TransitionIndex> index;
  std::vector<Transition> transitions;
};

}  // namespace

void BindTransitions(py::module_&, DatabaseClass& database) {
  database.def(
      "transitions",
      [](PyDatabase& d, const py::object& clip, uint32_t k, const std::string& symbol,
         bool previous, bool exact, bool confirmed_only) {
        const int64_t clip_id = ClipRef(clip);
        Found found = WithDatabase(*d.db, [&](Library& library) -> Result<Found> {
          auto index = FreshIndex(*d.db);
          if (!index) return index.error();
          if (!(*index)->RowOf(clip_id)) return WhyNotIndexed(library, **index, clip_id);
          Found out{*index, std::vector<Transition>(k)};
          TransitionScratch scratch;
          QueryOptions query;
          query.mode = exact ? SearchMode::kBruteForce : SearchMode::kAuto;
          query.confirmed_only = confirmed_only;
          auto n = previous ? out.index->Prev(clip_id, symbol, out.transitions, scratch, query)
                            : out.index->Next(clip_id, symbol, out.transitions, scratch, query);
          if (!n) return n.error();
          out.transitions.resize(*n);
          return out;
        });
        py::list rows;
        for (const Transition& t : found.transitions) {
          const BoundaryClip& c = found.index->clip(t.row);
          py::dict row;
          row["clip"] = RecordRef("clip", c.clip_id);
          row["symbol"] = found.index->symbols()[c.symbol];
          row["status"] = c.confirmed ? kConfirmed : kProposed;
          row["take"] = RecordRef("take", c.take_id);
          row["first"] = c.first;
          row["end"] = c.end;
          row["cost"] = t.cost;
          rows.append(row);
        }
        return rows;
      },
      py::arg("clip"), py::kw_only(), py::arg("k") = 10, py::arg("symbol") = "",
      py::arg("previous") = false, py::arg("exact") = false, py::arg("confirmed_only") = false,
      "The k clips that follow `clip` most smoothly (precede it with previous=True), best "
      "first, optionally of one symbol: the rows of `mogra transitions --json` (clip, symbol, "
      "status, take, first, end, cost). The index is built or refreshed when stale.");
  database.def(
      "cost_matrix",
      [](PyDatabase& d, const std::string& symbol) {
        CostMatrix matrix = WithDatabase(*d.db, [&](Library&) -> Result<CostMatrix> {
          auto index = FreshIndex(*d.db);
          if (!index) return index.error();
          int32_t id = kAnySymbol;
          if (!symbol.empty()) {
            auto found = (*index)->SymbolId(symbol);
            if (!found) {
              return MakeError(ErrorCode::kNotFound,
                               "no indexed clip has the symbol '" + symbol + "'");
            }
            id = static_cast<int32_t>(*found);
          }
          return ComputeCostMatrix(**index, id);
        });
        const auto n = static_cast<py::ssize_t>(matrix.size());
        std::vector<std::string> refs;
        for (int64_t id : matrix.clip_ids) refs.push_back(RecordRef("clip", id));
        return py::make_tuple(OwnedArray(std::move(matrix.costs), {n, n}), refs);
      },
      py::kw_only(), py::arg("symbol") = "",
      "(costs, clips): the transition cost of every ordered pair of indexed clips (of one "
      "symbol when given), float32 clips x clips, row = from (its end), column = to (its "
      "start), and the clip refs of the rows, as `mogra transitions --matrix` writes.");
}

}  // namespace mogra::python
