// migrate [--dry-run] [--json]: rewrite older take files in the current layout.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "db/take_migration.h"

namespace mogra::cli {
namespace {

int RunMigrate(const Context& context, bool dry_run, bool json) {
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  MigrateOptions options;
  options.dry_run = dry_run;
  Progress progress("migrating");
  options.progress = [&progress](size_t done, size_t total) { progress.Update(done, total); };
  auto report = MigrateTakes(*library, options);
  progress.Finish();
  if (!report) return ReportError(report.error());
  for (const std::string& failure : report->failures) {
    std::fprintf(stderr, "mogra: error: %s\n", failure.c_str());
  }
  if (json) {
    std::printf("%s\n", nlohmann::json{{"pending", report->pending},
                                       {"rewritten", report->rewritten},
                                       {"resumed", report->resumed},
                                       {"failed", report->failures.size()},
                                       {"failures", report->failures},
                                       {"bytes_before", report->bytes_before},
                                       {"bytes_after", report->bytes_after},
                                       {"dry_run", dry_run},
                                       {"layout", static_cast<int>(kCurrentTakeLayout)}}
                            .dump(2)
                            .c_str());
  } else if (dry_run) {
    std::printf("%zu take file(s) would be rewritten in layout %d (nothing written)\n",
                report->pending - report->failures.size(), static_cast<int>(kCurrentTakeLayout));
  } else if (report->pending == 0) {
    std::printf("every take file is in layout %d already, nothing to do\n",
                static_cast<int>(kCurrentTakeLayout));
  } else {
    std::printf("rewrote %zu take file(s) in layout %d (%s -> %s)%s; %zu failed\n",
                report->rewritten + report->resumed, static_cast<int>(kCurrentTakeLayout),
                FormatBytes(report->bytes_before).c_str(), FormatBytes(report->bytes_after).c_str(),
                report->resumed ? (", " + std::to_string(report->resumed) +
                                   " of them finishing an interrupted migration")
                                      .c_str()
                                : "",
                report->failures.size());
  }
  return report->failures.empty() ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterMigrateCommand(CLI::App& app, Context& context) {
  struct Args {
    bool dry_run = false, json = false;
  };
  auto args = std::make_shared<Args>();
  auto* command = app.add_subcommand(
      "migrate",
      "Rewrite take files of an older, larger layout in the current one (same channels, bit for "
      "bit; each file replaced atomically; safe to interrupt, run again to resume)");
  command->add_flag("--dry-run", args->dry_run, "Only count the take files to rewrite");
  command->add_flag("--json", args->json, "Print the report as JSON");
  command->callback([&context, args] {
    context.run = [&context, args] { return RunMigrate(context, args->dry_run, args->json); };
  });
}

}  // namespace mogra::cli
