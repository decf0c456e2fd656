// index [--rebuild], transitions clip:<id> [--symbol S] [--k N] [--prev], transitions --matrix.
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"
#include "synth/cost_matrix.h"
#include "synth/index_store.h"

namespace mogra::cli {
namespace {

Error Usage(const std::string& message) {
  return MakeError(ErrorCode::kInvalidInput, "usage: " + message);
}

struct IndexArgs {
  bool rebuild = false, json = false, explain = false;
  std::string clip, symbol, output;
  uint32_t k = 10;
  bool prev = false, exact = false, flann = false, confirmed = false, matrix = false;
};

// Loads the saved index, or builds (and saves) it when missing, stale or corrupt.
Result<EnsureResult> Ensure(Library& library, bool rebuild, bool quiet_rebuild) {
  Progress progress("indexing");
  EnsureOptions options;
  options.rebuild = rebuild;
  options.progress = [&progress](size_t done, size_t total) { progress.Update(done, total); };
  auto result = EnsureTransitionIndex(library, options);
  progress.Finish();
  if (result && result->built && !quiet_rebuild) {
    std::fprintf(stderr, "mogra: the transition index was %s; built it (%zu clips)\n",
                 IndexStateName(result->previous), result->index.size());
  }
  return result;
}

// mogra index --explain: the search each candidate range gets, and why.
void PrintSearchPlan(const TransitionIndex& index) {
  const TransitionIndexOptions& o = index.options();
  const std::string threshold = ExhaustiveThresholdText(o.exhaustive_threshold);
  const char* what =
      "the exact search (a box tree over the features' principal axes, then the full cost: "
      "exact, every one of the k best)";
  if (o.exhaustive_threshold == std::numeric_limits<uint32_t>::max()) {
    std::printf("\nsearch: every query is answered by %s; no FLANN structure is built.\n", what);
  } else {
    std::printf(
        "\nsearch: a query is answered by %s when its candidate rows number at most %s, and asks "
        "FLANN beyond (candidates re-ranked by the exact cost).\n",
        what, threshold.c_str());
  }
  std::printf("threshold %s: %s\n", threshold.c_str(), o.threshold_source.c_str());
  Table table({"CANDIDATES", "ROWS", "SEARCH", "WHY"});
  for (const SearchChoice& c : index.SearchPlan()) {
    table.AddRow({c.symbol < 0 ? "any symbol" : index.symbols()[size_t(c.symbol)],
                  std::to_string(c.rows), c.flann ? "flann" : "exact", c.reason});
  }
  std::printf("%s", table.Render({1}).c_str());
}

int RunIndex(const Context& context, const IndexArgs& args) {
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  auto result = Ensure(*library, args.rebuild, true);
  if (!result) return ReportError(result.error());
  const TransitionIndex& index = result->index;
  const BoundarySet& set = index.boundaries();
  if (args.json) {
    nlohmann::json symbols = nlohmann::json::object();
    for (uint32_t s = 0; s < index.symbols().size(); ++s) {
      const auto [first, last] = index.SymbolRows(s);
      symbols[index.symbols()[s]] = last - first;
    }
    nlohmann::json skipped = nlohmann::json::array();
    for (const auto& [clip_id, reason] : set.skipped) {
      skipped.push_back({{"clip", "clip:" + std::to_string(clip_id)}, {"reason", reason}});
    }
    std::printf("%s\n", nlohmann::json{{"directory", IndexDirectory(*library)},
                                       {"built", result->built},
                                       {"previous", IndexStateName(result->previous)},
                                       {"catalog_revision", set.catalog_revision},
                                       {"clips", index.size()},
                                       {"symbols", symbols},
                                       {"skipped", skipped},
                                       {"search", TransitionSearchJson(index)},
                                       {"reused_takes", result->reused_takes},
                                       {"seconds",
                                        {{"load", result->load_seconds},
                                         {"collect", result->collect_seconds},
                                         {"build", result->build_seconds},
                                         {"save", result->save_seconds}}}}
                            .dump(2)
                            .c_str());
    return kExitOk;
  }
  if (result->built) {
    std::printf(
        "built the transition index (it was %s): %zu clip(s) of %zu symbol(s), catalog "
        "revision %lld; features %.2f s (%zu take(s) reused from the stale index), build %.3f s, "
        "save %.3f s\n",
        IndexStateName(result->previous), index.size(), index.symbols().size(),
        static_cast<long long>(set.catalog_revision), result->collect_seconds, result->reused_takes,
        result->build_seconds, result->save_seconds);
  } else {
    std::printf(
        "the transition index is fresh: %zu clip(s) of %zu symbol(s), catalog revision "
        "%lld; loaded in %.3f s (mogra index --rebuild builds it again)\n",
        index.size(), index.symbols().size(), static_cast<long long>(set.catalog_revision),
        result->load_seconds);
  }
  Table table({"SYMBOL", "CLIPS", "CONFIRMED"});
  for (uint32_t s = 0; s < index.symbols().size(); ++s) {
    const auto [first, last] = index.SymbolRows(s);
    size_t confirmed = 0;
    for (uint32_t r = first; r < last; ++r) confirmed += index.clip(r).confirmed;
    table.AddRow({index.symbols()[s], std::to_string(last - first), std::to_string(confirmed)});
  }
  std::printf("%s", table.Render({1, 2}).c_str());
  if (args.explain) PrintSearchPlan(index);
  if (!set.skipped.empty()) {
    std::printf("%zu labelled clip(s) left out, e.g. clip:%lld: %s\n", set.skipped.size(),
                static_cast<long long>(set.skipped.front().first),
                set.skipped.front().second.c_str());
  }
  return kExitOk;
}

int RunMatrix(Library& library, const TransitionIndex& index, const IndexArgs& args) {
  int32_t symbol = kAnySymbol;
  if (!args.symbol.empty()) {
    auto id = index.SymbolId(args.symbol);
    if (!id) {
      return ReportError(
          MakeError(ErrorCode::kNotFound, "no indexed clip has the symbol '" + args.symbol + "'"));
    }
    symbol = int32_t(*id);
  }
  auto matrix = ComputeCostMatrix(index, symbol);
  if (!matrix) return ReportError(matrix.error());
  if (Status written = WriteCostMatrixExr(*matrix, args.output); !written) {
    return ReportError(written.error());
  }
  std::string png = args.output;
  if (png.size() > 4 && png.substr(png.size() - 4) == ".exr") png.resize(png.size() - 4);
  png += ".png";
  float top = 0.0f;
  if (Status written = WriteCostMatrixPng(*matrix, png, &top); !written) {
    return ReportError(written.error());
  }
  (void)library;
  if (args.json) {
    std::printf("%s\n", nlohmann::json{{"exr", args.output},
                                       {"png", png},
                                       {"clips", matrix->size()},
                                       {"symbol", args.symbol},
                                       {"png_scale_max", top}}
                            .dump(2)
                            .c_str());
  } else {
    std::printf(
        "wrote %s (%zu x %zu transition costs, rows = from, columns = to; clip ids in the "
        "'mogra.clips' attribute) and %s (heat map, 0 to %.3g)\n",
        args.output.c_str(), matrix->size(), matrix->size(), png.c_str(), top);
  }
  return kExitOk;
}

int RunTransitions(const Context& context, const IndexArgs& args) {
  if (args.matrix == !args.clip.empty()) {
    return ReportError(
        Usage(args.matrix ? "--matrix takes no clip" : "give clip:<id> or --matrix"));
  }
  if (args.matrix && args.output.empty()) return ReportError(Usage("--matrix needs -o FILE.exr"));
  std::optional<int64_t> clip_id;
  if (!args.matrix) {
    auto id = ClipArg(args.clip);
    if (!id) return ReportError(id.error());
    clip_id = *id;
  }
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  auto ensured = Ensure(*library, false, false);
  if (!ensured) return ReportError(ensured.error());
  const TransitionIndex& index = ensured->index;
  if (args.matrix) return RunMatrix(*library, index, args);

  const auto row = index.RowOf(*clip_id);
  if (!row) return ReportError(WhyNotIndexed(*library, index, *clip_id));
  std::vector<Transition> out(args.k);
  TransitionScratch scratch;
  QueryOptions query;
  query.mode = args.exact   ? SearchMode::kBruteForce
               : args.flann ? SearchMode::kIndex
                            : SearchMode::kAuto;
  query.confirmed_only = args.confirmed;
  auto n = args.prev ? index.Prev(*clip_id, args.symbol, out, scratch, query)
                     : index.Next(*clip_id, args.symbol, out, scratch, query);
  if (!n) return ReportError(n.error());
  out.resize(*n);
  const BoundaryClip& self = index.clip(*row);
  const std::string& self_symbol = index.symbols()[self.symbol];
  const char* direction = args.prev ? "prev" : "next";
  if (args.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const Transition& t : out) {
      const BoundaryClip& c = index.clip(t.row);
      rows.push_back({{"clip", "clip:" + std::to_string(c.clip_id)},
                      {"symbol", index.symbols()[c.symbol]},
                      {"status", c.confirmed ? kConfirmed : kProposed},
                      {"take", "take:" + std::to_string(c.take_id)},
                      {"first", c.first},
                      {"end", c.end},
                      {"cost", t.cost}});
    }
    std::printf("%s\n", nlohmann::json{{"clip", "clip:" + std::to_string(*clip_id)},
                                       {"clip_symbol", self_symbol},
                                       {"direction", direction},
                                       {"symbol", args.symbol},
                                       {"exact", args.exact},
                                       {"transitions", rows}}
                            .dump(2)
                            .c_str());
    return kExitOk;
  }
  std::printf("clip:%lld (%s, take:%lld frames [%u, %u)): the %zu best clips to %s it%s%s\n",
              static_cast<long long>(*clip_id), self_symbol.c_str(),
              static_cast<long long>(self.take_id), self.first, self.end, out.size(),
              args.prev ? "precede" : "follow",
              args.symbol.empty() ? "" : (" of symbol '" + args.symbol + "'").c_str(),
              args.exact ? " (exact search)" : "");
  Table table({"RANK", "CLIP", "SYMBOL", "STATUS", "TAKE", "FRAMES", "COST"});
  for (size_t i = 0; i < out.size(); ++i) {
    const BoundaryClip& c = index.clip(out[i].row);
    table.AddRow({std::to_string(i + 1), "clip:" + std::to_string(c.clip_id),
                  index.symbols()[c.symbol], c.confirmed ? kConfirmed : kProposed,
                  "take:" + std::to_string(c.take_id),
                  "[" + std::to_string(c.first) + ", " + std::to_string(c.end) + ")",
                  FormatFixed(out[i].cost, 4)});
  }
  std::printf("%s", table.Render({0, 6}).c_str());
  return kExitOk;
}

}  // namespace

void RegisterIndexCommands(CLI::App& app, Context& context) {
  auto args = std::make_shared<IndexArgs>();
  auto* index = app.add_subcommand(
      "index", "Build or refresh the boundary-pose transition index (<db>/index/)");
  index->add_flag("--rebuild", args->rebuild, "Build even when the saved index is fresh");
  index->add_flag("--json", args->json, "Print the summary as JSON");
  index->add_flag("--explain", args->explain,
                  "Say which search answers each symbol's queries (exhaustive scan or FLANN) and "
                  "why: sizes, the threshold and where it came from");
  index->callback(
      [&context, args] { context.run = [&context, args] { return RunIndex(context, *args); }; });

  auto* transitions = app.add_subcommand(
      "transitions",
      "The best clips to follow (or precede) a clip, by transition cost; or the cost matrix");
  transitions->add_option("clip", args->clip, "clip:<id>");
  transitions->add_option("--symbol", args->symbol, "Only candidates of this symbol");
  transitions->add_option("--k", args->k, "How many candidates")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  transitions->add_flag("--prev", args->prev, "Clips that precede the clip, not follow it");
  transitions->add_flag(
      "--exact", args->exact,
      "Scan every candidate, no tree (the flat scan: the same answers as the default, which is "
      "exact too up to the index's threshold; for checking; mogra index --explain)");
  transitions
      ->add_flag("--flann", args->flann,
                 "FLANN search wherever the index built a FLANN tree (ranges above its "
                 "threshold: none at the default, which has no limit); exact elsewhere")
      ->excludes("--exact");
  transitions->add_flag("--confirmed", args->confirmed, "Only confirmed candidates");
  transitions->add_flag("--matrix", args->matrix,
                        "Write the clip-to-clip cost matrix (OpenEXR) and a PNG heat map");
  transitions->add_option("-o,--output", args->output, "With --matrix: the .exr file to write");
  transitions->add_flag("--json", args->json, "Print JSON");
  transitions->callback([&context, args] {
    context.run = [&context, args] { return RunTransitions(context, *args); };
  });
}

}  // namespace mogra::cli
