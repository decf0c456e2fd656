// label --propagate: kNN label propagation from confirmed clips to proposed ones
// (db/label_propagation.h, the same loop the annotator runs).
#include <cstdio>

#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"
#include "db/label_propagation.h"

namespace mogra::cli {

// On one label track: its confirmed clips label its proposals.
int RunPropagate(Library& library, const std::string& who, const std::optional<std::string>& track,
                 uint32_t k, const std::string& reference) {
  ClipStore store(library, who, track);
  LabelPropagationOptions options;
  options.loop.k = k;
  options.features.reference =
      reference == "capture-z" ? DirectionReference::kCaptureZ : DirectionReference::kFacing;
  Progress progress("features");
  auto report = PropagateLabels(store, options,
                                [&](size_t done, size_t total) { progress.Update(done, total); });
  progress.Finish();
  if (!report) return ReportError(report.error());
  std::printf(
      "propagated from %zu confirmed clip(s) to %zu proposed clip(s) with k=%u: %zu relabelled, "
      "%zu confidence(s) updated (mogra confirm --above C accepts the confident ones)\n",
      report->confirmed, report->clips - report->confirmed, k, report->relabelled,
      report->changed - report->relabelled);
  return kExitOk;
}

}  // namespace mogra::cli
