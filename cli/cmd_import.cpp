// import FILES|DIRS…
#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "core/units.h"
#include "db/import.h"
#include "db/records_json.h"
#include "db/take_precision.h"
#include "importers/capture_import.h"

namespace mogra::cli {
namespace {

struct ImportArgs {
  std::vector<std::string> inputs;
  std::string scale, performer, session;
  double fps = 0.0;
  unsigned jobs = 0;
  int zip_level = ImportOptions{}.zip_level;
  std::string precision = "lossless";
  bool all_or_nothing = false;
  bool lenient = false;
  bool json = false;
};

void PrintJson(const ImportReport& report) {
  std::printf("%s\n", ImportReportJson(report).dump(2).c_str());
}

void PrintSummary(const ImportReport& report, double precision) {
  size_t takes = 0;
  for (const ImportedFile& file : report.files) {
    if (file.outcome == ImportOutcome::kImported) takes += file.take_ids.size();
    if (file.outcome == ImportOutcome::kUnchanged && !file.take_ids.empty()) {
      std::printf("%s: already imported as take:%lld (same SHA-256), nothing to do\n",
                  file.path.c_str(), static_cast<long long>(file.take_ids.front()));
    }
  }
  if (report.debris_removed) {
    std::printf("note: removed %zu temp file(s) left in takes/ by an import that stopped\n",
                report.debris_removed);
  }
  if (report.interrupted) {
    std::printf(
        "interrupted: %zu take(s) from %zu file(s) were committed and are kept; %zu file(s) not "
        "imported "
        "(run the same import again to finish: what is in already is skipped)\n",
        takes, report.imported, report.skipped);
    return;
  }
  std::printf("imported %zu file(s) as %zu take(s), %llu frames; %zu unchanged, %zu failed%s",
              report.imported, takes, static_cast<unsigned long long>(report.frames),
              report.unchanged, report.failed,
              report.skipped ? (", " + std::to_string(report.skipped) + " skipped").c_str() : "");
  if (report.imported > 0) {  // a rate over files that were not imported would measure nothing
    const double mb = report.bytes / 1e6;
    std::printf("; %.1f MB in %.2f s (%.1f MB/s), %s stored", mb, report.seconds,
                report.seconds > 0 ? mb / report.seconds : 0.0,
                FormatBytes(report.exr_bytes).c_str());
  }
  std::printf("\n");
  if (precision > 0.0 && takes > 0) {
    std::printf(
        "precision: %zu of %zu take(s) stored lossily within %.4g mm (largest FK error "
        "%.4g mm); the others bit-exact (bound not met, or not smaller)\n",
        report.lossy_takes, takes, precision * 1e3, report.max_fk_error * 1e3);
  }
}

// Ctrl-C (SIGINT) and SIGTERM during an import: ask it to stop at the next batch boundary. A
// second Ctrl-C ends the process at once (the default action is back), which is still safe:
// the commit protocol survives a kill at any moment.
std::atomic<bool> g_stop_requested{false};

void OnStopSignal(int) {
  g_stop_requested.store(true);
  static const char kMessage[] =
      "\nmogra: stopping after the current batch (Ctrl-C again to quit at once; that is safe "
      "too)\n";
  (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  struct sigaction restore {};
  restore.sa_handler = SIG_DFL;
  ::sigaction(SIGINT, &restore, nullptr);
  ::sigaction(SIGTERM, &restore, nullptr);
}

void CatchStopSignals() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

int RunImport(const Context& context, const ImportArgs& args) {
  // Import allocates and frees file-sized buffers per take. glibc would hand each one back to the
  // kernel (mmap/munmap) and fault it in again; keeping them in the heap is faster (measured in
  // docs/benchmarks.md, "import and malloc"). Only here: the server and synthesis were not
  // measured with it, and a long-running server should give memory back.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  ImportOptions options;
  options.inputs = args.inputs;
  if (!args.scale.empty()) {
    options.metres_per_unit = ParseLengthUnit(args.scale);
    if (!options.metres_per_unit) {
      return ReportError(UsageError(
          "--scale expects m, cm, mm, in, ft, cmu or metres per unit, found '" + args.scale + "'"));
    }
  }
  if (args.fps != 0.0) {
    if (!(args.fps > 0.0 && args.fps <= 10000.0)) {
      return ReportError(UsageError("--fps expects frames per second in (0, 10000], found " +
                                    std::to_string(args.fps)));
    }
    options.fps = args.fps;
  }
  if (!args.performer.empty()) options.performer = args.performer;
  if (!args.session.empty()) options.session = args.session;
  options.jobs = args.jobs;
  options.zip_level = args.zip_level;
  auto precision = ParsePrecision(args.precision);
  if (!precision) return ReportError(UsageError(precision.error().message));
  options.precision = *precision;
  options.all_or_nothing = args.all_or_nothing;
  options.lenient = args.lenient;
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  Progress progress("importing");
  options.progress = [&progress](const ImportProgress& p) {
    progress.Update(p.bytes_done, p.bytes_total,
                    std::to_string(p.files_done) + "/" + std::to_string(p.files_total) + " files");
  };
  options.stop = &g_stop_requested;
  CatchStopSignals();
  auto report = ImportFiles(*library, options);
  progress.Finish();
  if (!report) return ReportError(report.error());
  for (const ImportedFile& file : report->files) {
    if (file.outcome == ImportOutcome::kFailed)
      std::fprintf(stderr, "mogra: error: %s\n", file.message.c_str());
    const bool bvh =
        DetectCaptureFormat({}, file.path).value_or(CaptureFormat::kBvh) == CaptureFormat::kBvh;
    for (const std::string& warning : file.warnings) {
      std::fprintf(stderr, "mogra: warning: %s (%s, recorded on the take)\n", warning.c_str(),
                   bvh ? "accepted by --lenient" : "approximated");
    }
  }
  if (args.json) {
    PrintJson(*report);
  } else {
    PrintSummary(*report, options.precision);
  }
  if (report->interrupted) return kExitInterrupted;
  return report->failed > 0 ? kExitFailure : kExitOk;
}

}  // namespace

void RegisterImportCommand(CLI::App& app, Context& context) {
  auto args = std::make_shared<ImportArgs>();
  auto* import =
      app.add_subcommand("import",
                         "Import capture files (BVH, glTF .glb/.gltf, FBX; or directories of "
                         "them) into the database");
  import
      ->add_option("inputs", args->inputs,
                   "Capture files (.bvh, .glb, .gltf, .fbx), or directories searched "
                   "recursively for them")
      ->required();
  import->add_option("--performer", args->performer, "Performer recorded with every imported take");
  import->add_option("--session", args->session,
                     "Capture session recorded with every imported take");
  import->add_option(
      "--scale", args->scale,
      "File unit: m, cm, mm, in, ft, cmu (CMU ASF unit) or metres per unit; detected when absent");
  import->add_option("--jobs,-j", args->jobs, "Parallel workers (default: all cores)");
  import->add_option("--fps", args->fps,
                     "Frame rate glTF and FBX animations are sampled at (default: the file's own "
                     "key rate when its keys are evenly spaced, else 30); BVH keeps its frames");
  import
      ->add_option("--zip-level", args->zip_level,
                   "Deflate level of the take files' chunks: 0 (stored), 1 (fastest) to 12 "
                   "(smallest); default 2 (the measured knee: within 1% of level 6's size, a fifth "
                   "less CPU)")
      ->check(CLI::Range(0, 12));
  import
      ->add_option("--precision", args->precision,
                   "How new takes are stored: lossless (bit-exact, the default), lossy (FK error "
                   "of every joint within 0.1 mm), or an FK error bound such as 0.05mm, 0.1cm; "
                   "checked per take, which is stored bit-exactly if it cannot meet it. Takes "
                   "already imported are never changed")
      ->capture_default_str();
  import->add_flag("--all-or-nothing", args->all_or_nothing, "Import nothing if any file fails");
  import->add_flag("--lenient", args->lenient,
                   "Accept near-miss BVH files: a frame count that disagrees with 'Frames:', "
                   "trailing text after the last frame, a last line cut off; each is a warning "
                   "recorded on the take (see mogra info)");
  import->add_flag("--json", args->json, "Print the per-file report as JSON");
  import->callback([&context, args] {
    context.run = [&context, args] { return RunImport(context, *args);
};
}  // namespace mogra::cli
);
}

}  // namespace mogra::cli
