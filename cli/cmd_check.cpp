// check [--repair]
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "db/check.h"
#include "synth/index_store.h"

namespace mogra::cli {
namespace {

const char* KindName(CheckIssue::Kind kind) {
  switch (kind) {
    case CheckIssue::Kind::kCatalog:
      return "catalog";
    case CheckIssue::Kind::kMissingFile:
      return "missing-file";
    case CheckIssue::Kind::kMismatch:
      return "mismatch";
    case CheckIssue::Kind::kOrphanFile:
      return "orphan-file";
    case CheckIssue::Kind::kInProgress:
      return "in-progress";
    case CheckIssue::Kind::kDebris:
      return "import-debris";
  }
  return "?";
}

int RunCheck(const Context& context, bool repair, bool json) {
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  Progress progress("checking");
  auto report = CheckLibrary(
      *library, repair, [&progress](size_t done, size_t total) { progress.Update(done, total); });
  progress.Finish();
  if (!report) return ReportError(report.error());
  // The transition index is derived data (mogra index rebuilds it): reported, never a failure.
  auto index = CheckTransitionIndex(*library);
  if (!index) return ReportError(index.error());
  const bool index_note = index->state != IndexState::kFresh &&
                          (index->expected || index->state != IndexState::kMissing);
  if (json) {
    nlohmann::json issues = nlohmann::json::array();
    for (const CheckIssue& issue : report->issues) {
      issues.push_back({{"kind", KindName(issue.kind)},
                        {"subject", issue.subject},
                        {"message", issue.message},
                        {"repaired", issue.repaired}});
    }
    nlohmann::json layouts = nlohmann::json::object();
    for (const auto& [layout, count] : report->takes_by_layout) {
      layouts[std::to_string(layout)] = count;
    }
    std::printf("%s\n", nlohmann::json{{"takes_checked", report->takes_checked},
                                       {"takes_by_layout", layouts},
                                       {"consistent", report->consistent()},
                                       {"index",
                                        {{"state", IndexStateName(index->state)},
                                         {"expected", index->expected},
                                         {"message", index->message}}},
                                       {"issues", issues}}
                            .dump(2)
                            .c_str());
  } else {
    // A dead import can leave dozens of temp files: the same finding is printed for the first few
    // and then counted (--json lists every one).
    constexpr size_t kShownAlike = 3;
    std::map<std::tuple<CheckIssue::Kind, std::string, bool>, size_t> alike;
    for (const CheckIssue& issue : report->issues) {
      const size_t seen = ++alike[{issue.kind, issue.message, issue.repaired}];
      if (seen > kShownAlike) continue;
      std::printf("%s: %s: %s%s\n", KindName(issue.kind), issue.subject.c_str(),
                  issue.message.c_str(), issue.repaired ? " (removed)" : "");
    }
    for (const auto& [key, count] : alike) {
      if (count <= kShownAlike) continue;
      std::printf("%s: … and %zu more like these%s (check --json lists them all)\n",
                  KindName(std::get<0>(key)), count - kShownAlike,
                  std::get<2>(key) ? ", removed" : "");
    }
    const size_t orphans = static_cast<size_t>(
        std::count_if(report->issues.begin(), report->issues.end(), [](const CheckIssue& i) {
          return i.kind == CheckIssue::Kind::kOrphanFile && !i.repaired;
        }));
    std::printf("checked %zu take(s): %s\n", report->takes_checked,
                report->consistent() ? "consistent"
                : orphans == report->issues.size()
                    ? "orphan files found (run 'mogra check --repair' to remove them)"
                    : "PROBLEMS FOUND");
    if (index_note)
      std::printf("index-%s: %s\n", IndexStateName(index->state), index->message.c_str());
    if (auto old = report->takes_by_layout.find(1); old != report->takes_by_layout.end()) {
      std::printf(
          "layout-1: %zu take file(s) in the older, larger layout (readable; 'mogra "
          "migrate' rewrites them)\n",
          old->second);
    }
  }
  return report->consistent() ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterCheckCommand(CLI::App& app, Context& context) {
  struct Args {
    bool repair = false, json = false;
  };
  auto args = std::make_shared<Args>();
  auto* command = app.add_subcommand(
      "check", "Verify every take file against the catalog and look for orphans");
  command->add_flag("--repair", args->repair, "Remove orphan files left by interrupted imports");
  command->add_flag("--json", args->json, "Print the report as JSON");
  command->callback([&context, args] {
    context.run = [&context, args] { return RunCheck(context, args->repair, args->json); };
  });
}

}  // namespace mogra::cli
