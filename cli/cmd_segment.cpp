// segment take:<id>…|--all --method contacts|speed|labels, labels export.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "annotate/label_track.h"
#include "annotate/rules.h"
#include "annotate/segment_take.h"
#include "cli/context.h"
#include "cli/output.h"
#include "core/file_io.h"
#include "db/clips.h"
#include "db/label_tracks.h"
#include "db/segmentation.h"

namespace mogra::cli {
namespace {

struct SegmentArgs {
  std::vector<std::string> takes;
  bool all = false, json = false, allow_overlaps = false, replace = false, parents = false;
  std::string method = "contacts", file, reference = "facing", format, status;
  double min_seconds = 0.5, max_seconds = 4.0;
  RuleOptions rules;  // thresholds of the rule labels, overridable from the command line
};

Result<std::vector<TakeRecord>> SelectTakes(Library& library, const SegmentArgs& args) {
  auto all = library.ListTakes();
  if (!all) return all.error();
  if (args.all) return all;
  if (args.takes.empty())
    return MakeError(ErrorCode::kInvalidInput, "usage: give take:<id>… or --all");
  std::vector<TakeRecord> chosen;
  for (const std::string& ref : args.takes) {
    auto id = ParseTakeRef(ref);
    if (!id)
      return MakeError(ErrorCode::kInvalidInput, "usage: expected take:<id>, found '" + ref + "'");
    auto take = library.GetTake(*id);
    if (!take) return take.error();
    chosen.push_back(*take);
  }
  return chosen;
}

SegmentTakeOptions SegmentOptions(const SegmentArgs& args) {
  SegmentTakeOptions options;
  options.method = SegmentMethodFromName(args.method).value_or(SegmentMethod::kContacts);
  options.speed.min_seconds = args.min_seconds;
  options.speed.max_seconds = args.max_seconds;
  options.rules = args.rules;
  options.rules.reference =
      args.reference == "capture-z" ? DirectionReference::kCaptureZ : DirectionReference::kFacing;
  return options;
}

const char* FormatTitle(LabelFormat format) {
  switch (format) {
    case LabelFormat::kCsv:
      return "CSV";
    case LabelFormat::kJson:
      return "JSON rows";
    case LabelFormat::kBabel:
      return "BABEL JSON";
  }
  return "?";
}

// "…, 5 earlier proposal(s) replaced, 2 kept (…)": what a run did to a take's clips.
std::string Summary(const SegmentResult& r) {
  std::string text = std::to_string(r.added) + " clip(s) added";
  if (r.updated) text += ", " + std::to_string(r.updated) + " updated";
  if (r.unchanged) text += ", " + std::to_string(r.unchanged) + " already there";
  text += ", " + std::to_string(r.removed_proposed) + " earlier proposal(s) replaced";
  if (r.kept_proposed) {
    text += ", " + std::to_string(r.kept_proposed) +
            " kept where the new clips do not cover them (--replace removes them)";
  }
  text += ", " + std::to_string(r.kept_confirmed) + " confirmed clip(s) kept";
  if (r.skipped_overlapping) {
    text += " (" + std::to_string(r.skipped_overlapping) +
            " new clip(s) skipped: they overlap a confirmed clip)";
  }
  return text;
}

std::string CommandLine(const SegmentArgs& args) {
  std::string line = "segment";
  if (args.all) line += " --all";
  for (const std::string& take : args.takes) line += " " + take;
  line += " --method " + args.method;
  if (!args.file.empty()) line += " --file " + args.file;
  if (args.replace) line += " --replace";
  return line;
}

SegmentMode Mode(const SegmentArgs& args) {
  return args.replace ? SegmentMode::kReplace : SegmentMode::kKeepUncovered;
}

int RunMotionSegmenter(Library& library, const Context& context, const SegmentArgs& args) {
  auto takes = SelectTakes(library, args);
  if (!takes) return ReportError(takes.error());
  // Compute every take first, then write them all as one command (one batch: one undo reverts
  // it), so the write lock is held for the writes only, not for the motion analysis.
  Progress progress("segmenting");
  std::vector<SegmentedTake> done;
  const SegmentTakeOptions options = SegmentOptions(args);
  size_t failed = 0, seen = 0;
  for (const TakeRecord& record : *takes) {
    progress.Update(++seen, takes->size(), record.name);
    auto take = library.LoadTake(record.id);
    if (!take) return ReportError(take.error());
    auto segmentation = SegmentTake(*take, options);
    if (!segmentation) {
      progress.Finish();
      std::fprintf(stderr, "mogra: error: take:%lld (%s): %s\n", static_cast<long long>(record.id),
                   record.name.c_str(), segmentation.error().message.c_str());
      ++failed;
      continue;
    }
    done.push_back(ToSegmentedTake(record.id, *segmentation, options.method));
  }
  progress.Finish();
  ClipStore store(library, context.Author());
  const std::string command = CommandLine(args);
  auto open = store.BeginCommand(command);
  if (!open) return ReportError(open.error());
  SegmentResult total;
  for (const SegmentedTake& segmented : done) {
    auto result = StoreSegmentation(store, segmented, command, Mode(args));
    if (!result) return ReportError(result.error());
    total += *result;
  }
  if (Status committed = open->Commit(); !committed) return ReportError(committed.error());
  std::printf("segmented %zu take(s) with %s: %s%s\n", done.size(), args.method.c_str(),
              Summary(total).c_str(),
              failed ? (", " + std::to_string(failed) + " take(s) failed").c_str() : "");
  return failed ? kExitFailure : kExitOk;
}

std::vector<TakeInfo> TakeInfos(const std::vector<TakeRecord>& takes) {
  std::vector<TakeInfo> infos;
  infos.reserve(takes.size());
  for (const TakeRecord& take : takes)
    infos.push_back({take.id, take.name, take.frames, take.frame_time});
  return infos;
}

int RunLabelTrack(Library& library, const Context& context, const SegmentArgs& args) {
  auto takes = library.ListTakes();
  if (!takes) return ReportError(takes.error());
  auto text = ReadWholeFile(args.file);
  if (!text) return ReportError(text.error());
  auto format = DetectLabelFormat(args.file, *text);
  if (!format) return ReportError(format.error());
  LabelTrackOptions options;
  options.allow_overlaps = args.allow_overlaps;
  const std::vector<TakeInfo> infos = TakeInfos(*takes);
  auto rows = ParseLabelTrack(*text, args.file, *format, infos, options);
  if (!rows) return ReportError(rows.error());  // nothing applied
  ClipStore store(library, context.Author());
  auto report = ApplyLabelRows(store, *rows, args.file, Mode(args), CommandLine(args));
  if (!report) return ReportError(report.error());  // nothing applied
  std::printf("applied %zu label row(s) from %s (%s) to %zu take(s): %s\n", rows->size(),
              args.file.c_str(), FormatTitle(*format), report->takes,
              Summary(report->clips).c_str());
  if (report->events_added || report->events_present || report->relations_added ||
      report->relations_present || report->relations_skipped) {
    std::printf("events: %zu added, %zu already there; relations: %zu added, %zu already there",
                report->events_added, report->events_present, report->relations_added,
                report->relations_present);
    if (report->relations_skipped)
      std::printf(", %zu skipped (a clip of theirs was skipped)", report->relations_skipped);
    std::printf("\n");
  }
  return kExitOk;
}

int RunSegment(Library& library, const Context& context, const SegmentArgs& args) {
  if (args.method == "labels") {
    if (args.file.empty()) return ReportError(UsageError("--method labels needs --file FILE"));
    return RunLabelTrack(library, context, args);
  }
  if (!args.file.empty()) return ReportError(UsageError("--file is for --method labels"));
  return RunMotionSegmenter(library, context, args);
}

// The format of a label track to write: --format, else the extension; the two must agree.
Result<LabelFormat> ExportFormat(const SegmentArgs& args) {
  const size_t dot = args.file.find_last_of("./");
  std::string extension =
      dot == std::string::npos || args.file[dot] == '/' ? "" : args.file.substr(dot);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::optional<LabelFormat> named =
      args.format.empty() ? std::nullopt : LabelFormatFromName(args.format);
  if (named) {
    const bool fits = extension == ".csv"    ? *named == LabelFormat::kCsv
                      : extension == ".json" ? *named != LabelFormat::kCsv
                                             : true;
    if (!fits) {
      return UsageError("--format " + args.format + " does not fit '" + args.file + "' (" +
                        extension + "): name the file ." +
                        (*named == LabelFormat::kCsv ? "csv" : "json") + ", or leave --format out");
    }
    return *named;
  }
  if (extension == ".csv") return LabelFormat::kCsv;
  if (extension == ".json") return LabelFormat::kJson;
  return UsageError("cannot tell the format of '" + args.file +
                    "' from its name: end it in .csv or .json, or give --format csv|json|babel");
}

int RunLabelsExport(Library& library, const Context& context, const SegmentArgs& args) {
  auto takes = library.ListTakes();
  if (!takes) return ReportError(takes.error());
  auto format = ExportFormat(args);
  if (!format) return ReportError(format.error());
  ClipQuery query;
  if (!args.status.empty()) query.status = args.status;
  ClipStore store(library, context.Author());
  auto exported = ExportLabelRows(store, query);
  if (!exported) return ReportError(exported.error());
  auto text = WriteLabelTrack(exported->rows, *format, TakeInfos(*takes));
  if (!text) return ReportError(text.error());
  if (Status written = WriteOutputFile(args.file, *text, args.parents); !written)
    return ReportError(written.error());
  std::printf(
      "wrote %zu label row(s) to %s as %s: status, confidence, performer, tags, origin, %zu "
      "event(s) and %zu "
      "relation(s)\n",
      exported->rows.size(), args.file.c_str(), FormatTitle(*format), exported->events_written,
      exported->relations_written);
  if (exported->events_outside_clips) {
    std::printf(
        "note: %zu event(s) lie outside every exported clip and are not in the track (a label "
        "track holds "
        "clips)\n",
        exported->events_outside_clips);
  }
  if (exported->relations_left_out) {
    std::printf("note: %zu relation(s) to clips outside --status %s are not in the track\n",
                exported->relations_left_out, args.status.c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterSegmentCommands(CLI::App& app, Context& context) {
  auto args = std::make_shared<SegmentArgs>();
  auto* segment = app.add_subcommand(
      "segment", "Cut takes into proposed clips (confirmed clips are never replaced)");
  segment->add_option("takes", args->takes, "take:<id>…");
  segment->add_flag("--all", args->all, "Every take in the database");
  segment
      ->add_option("--method", args->method,
                   "contacts (locomotion half cycles at foot contacts), speed (cuts at minima of "
                   "body speed), "
                   "labels (a label track FILE: CSV, JSON rows or BABEL JSON)")
      ->check(CLI::IsMember({"contacts", "speed", "labels"}))
      ->capture_default_str();
  segment->add_option("--file,--labels", args->file, "Label track for --method labels");
  segment
      ->add_option(
          "--reference", args->reference,
          "Walk direction relative to the body's facing, or to the capture's +Z (capture-z)")
      ->check(CLI::IsMember({"facing", "capture-z"}))
      ->capture_default_str();
  segment->add_option("--min-seconds", args->min_seconds, "speed: shortest clip")
      ->capture_default_str();
  segment->add_option("--max-seconds", args->max_seconds, "speed: longest clip")
      ->capture_default_str();
  segment->add_flag("--allow-overlaps", args->allow_overlaps,
                    "labels: rows of one take may overlap");
  segment->add_flag(
      "--replace", args->replace,
      "Remove every earlier proposal of the takes, even where the new clips leave frames uncovered "
      "(default: an earlier proposal goes only where the new clips cover all of it)");
  segment
      ->add_option("--idle-speed", args->rules.idle_speed,
                   "Rule labels: idle below this pelvis speed, m/s")
      ->capture_default_str();
  segment
      ->add_option("--run-speed", args->rules.run_speed,
                   "Rule labels: a run at this speed even without flight, m/s")
      ->capture_default_str();
  segment
      ->add_option("--dash-speed", args->rules.dash_speed,
                   "Rule labels: dash instead of run from this speed, m/s")
      ->capture_default_str();
  segment
      ->add_option("--min-flight", args->rules.min_flight_fraction,
                   "Rule labels: share of a half cycle with no foot down that makes a run")
      ->capture_default_str();
  segment
      ->add_option("--forward-degrees", args->rules.forward_degrees,
                   "Rule labels: a walk within this angle of the reference is forward")
      ->capture_default_str();
  segment->callback([&context, args] {
    context.run = [&context, args] {
      auto library = context.OpenLibrary();
      if (!library) return ReportError(library.error());
      return RunSegment(*library, context, *args);
    };
  });

  auto* labels = app.add_subcommand("labels", "Label tracks");
  labels->require_subcommand(1);
  auto* export_command =
      labels->add_subcommand("export",
                             "Write clips as a label track (CSV, JSON rows or BABEL) with their "
                             "status, confidence, performer, tags, "
                             "origin, events and relations: `segment --method labels --file FILE` "
                             "applies it back unchanged");
  export_command->add_option("file", args->file, "Output file (.csv or .json)")->required();
  export_command->add_flag("--parents", args->parents,
                           "Create the file's folder when it is missing");
  export_command
      ->add_option("--format", args->format, "csv, json or babel (default: from the extension)")
      ->check(CLI::IsMember({"csv", "json", "babel"}));
  export_command->add_option("--status", args->status, "Only clips with this status")
      ->check(CLI::IsMember({"proposed", "confirmed"}));
  export_command->callback([&context, args] {
    context.run = [&context, args] {
      auto library = context.OpenLibrary();
      if (!library) return ReportError(library.error());
      return RunLabelsExport(*library, context, *args);
    };
  });
}

}  // namespace mogra::cli
