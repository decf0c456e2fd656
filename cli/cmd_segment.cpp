// segment take:<id>…|--all --method contacts|speed|labels|examples, labels export.
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "annotate/label_track.h"
#include "annotate/rules.h"
#include "annotate/segment_take.h"
#include "cli/context.h"
#include "cli/output.h"
#include "core/file_io.h"
#include "db/clips.h"
#include "db/example_segmentation.h"
#include "db/label_tracks.h"
#include "db/records_json.h"
#include "db/segmentation.h"

namespace mogra::cli {
namespace {

struct SegmentArgs {
  std::vector<std::string> takes;
  bool all = false, json = false, allow_overlaps = false, replace = false, parents = false;
  std::string method = "contacts", file, reference = "facing", format, status;
  double min_seconds = 0.5, max_seconds = 4.0;
  RuleOptions rules;  // thresholds of the rule labels, overridable from the command line
  // --method examples
  std::vector<std::string> symbols, examples;
  size_t max_examples = 8;
  ExampleSearchOptions search;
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
  for (const std::string& symbol : args.symbols) line += " --symbol " + symbol;
  for (const std::string& example : args.examples) line += " --example " + example;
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
  std::vector<std::pair<int64_t, TakeSegmentation>> segmented;
  std::map<std::string, std::vector<size_t>> sessions;  // SessionKey → indices into segmented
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
    sessions[RuleSessionKey(record)].push_back(segmented.size());
    segmented.emplace_back(record.id, std::move(*segmentation));
  }
  progress.Finish();
  // The rule labels of a session's takes come from the session's speeds together.
  for (const auto& [key, members] : sessions) {
    std::vector<TakeSegmentation*> group;
    for (size_t i : members) group.push_back(&segmented[i].second);
    LabelSessionTakes(group, options.rules);
  }
  std::vector<SegmentedTake> done;
  done.reserve(segmented.size());
  for (const auto& [id, segmentation] : segmented) {
    done.push_back(ToSegmentedTake(id, segmentation, options.method));
  }
  ClipStore store(library, context.Author(), context.track);
  const std::string command = CommandLine(args);
  auto open = store.BeginCommand(command);
  if (!open) return ReportError(open.error());
  SegmentResult total;
  for (const SegmentedTake& take : done) {
    auto result = StoreSegmentation(store, take, command, Mode(args));
    if (!result) return ReportError(result.error());
    total += *result;
  }
  if (Status committed = open->Commit(); !committed) return ReportError(committed.error());
  std::printf("segmented %zu take(s) with %s: %s%s\n", done.size(), args.method.c_str(),
              Summary(total).c_str(),
              failed ? (", " + std::to_string(failed) + " take(s) failed").c_str() : "");
  return failed ? kExitFailure : kExitOk;
}

// "clip:N" (the clip's frames and symbol) or "take:N:FIRST-END" (with the one --symbol).
Result<ExampleSpec> ParseExample(ClipStore& store, Library& library, const std::string& text,
                                 const std::vector<std::string>& symbols) {
  if (auto clip_id = ParseClipRef(text); clip_id && text.rfind("clip:", 0) == 0) {
    auto clip = store.Get(*clip_id);
    if (!clip) return clip.error();
    return ExampleSpec{clip->take_id, {clip->first, clip->end}, clip->symbol, clip->id};
  }
  const size_t colon = text.rfind(':'), dash = text.rfind('-');
  const auto usage = [&](const std::string& what) {
    return UsageError("--example '" + text + "': expected clip:N or take:N:FIRST-END, " + what);
  };
  if (text.rfind("take:", 0) != 0 || colon == std::string::npos || colon < 5 ||
      dash == std::string::npos || dash < colon)
    return usage("found neither");
  auto take_id = ParseTakeRef(text.substr(0, colon));
  if (!take_id) return usage("found the take '" + text.substr(0, colon) + "'");
  uint32_t first = 0, end = 0;
  try {
    size_t used = 0;
    const std::string a = text.substr(colon + 1, dash - colon - 1), b = text.substr(dash + 1);
    const unsigned long fa = std::stoul(a, &used);
    if (used != a.size() || a.empty() || a[0] == '-') throw std::invalid_argument(a);
    const unsigned long fb = std::stoul(b, &used);
    if (used != b.size() || b.empty() || b[0] == '-') throw std::invalid_argument(b);
    if (fa > UINT32_MAX || fb > UINT32_MAX) throw std::out_of_range(b);
    first = static_cast<uint32_t>(fa);
    end = static_cast<uint32_t>(fb);
  } catch (const std::exception&) {
    return usage("found frames that are not whole numbers");
  }
  if (symbols.size() != 1) {
    return UsageError("--example " + text +
                      " names frames, not a clip: give exactly one --symbol for it (found " +
                      std::to_string(symbols.size()) + ")");
  }
  auto take = library.GetTake(*take_id);
  if (!take) return take.error();
  if (!(first < end && end <= take->frames)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "--example " + text +
                         ": expected FIRST < END <= " + std::to_string(take->frames) +
                         " (the frames of take:" + std::to_string(*take_id) + "), found " +
                         std::to_string(first) + "-" + std::to_string(end));
  }
  return ExampleSpec{*take_id, {first, end}, symbols.front(), std::nullopt};
}

int RunExampleSegmenter(Library& library, const Context& context, const SegmentArgs& args) {
  if (args.symbols.empty() && args.examples.empty()) {
    return ReportError(
        UsageError("--method examples needs --symbol S (its confirmed clips are "
                   "the examples) or --example clip:N|take:N:FIRST-END"));
  }
  auto takes = SelectTakes(library, args);
  if (!takes) return ReportError(takes.error());
  ClipStore store(library, context.Author(), context.track);
  std::vector<ExampleSpec> examples;
  if (args.examples.empty()) {
    auto confirmed = ConfirmedExamples(store, args.symbols, args.max_examples);
    if (!confirmed) return ReportError(confirmed.error());
    examples = std::move(*confirmed);
  }
  for (const std::string& text : args.examples) {
    auto example = ParseExample(store, library, text, args.symbols);
    if (!example) return ReportError(example.error());
    examples.push_back(std::move(*example));
  }
  std::vector<int64_t> targets;
  for (const TakeRecord& record : *takes) targets.push_back(record.id);
  // Search every take first, then write them all as one command (one batch, one undo).
  Progress progress("searching");
  auto found = SegmentByExamples(library, store, examples, targets, args.search,
                                 [&progress](size_t done, size_t total, const std::string& name) {
                                   progress.Update(done, total, name);
                                 });
  progress.Finish();
  if (!found) return ReportError(found.error());
  for (const auto& [take_id, message] : found->failed) {
    std::fprintf(stderr, "mogra: error: take:%lld: %s\n", static_cast<long long>(take_id),
                 message.c_str());
  }
  auto stored = StoreExampleSegmentation(store, *found, CommandLine(args), Mode(args));
  if (!stored) return ReportError(stored.error());
  const SegmentResult& total = *stored;

  std::map<std::string, size_t> per_symbol;
  for (const ExampleProposalRecord& p : found->proposals) ++per_symbol[p.proposal.symbol];
  if (args.json) {
    std::printf("%s\n", ExampleSegmentationJson(examples, *found, total).dump(2).c_str());
  } else {
    for (size_t s = 0; s < found->symbols.size(); ++s) {
      size_t count = 0;
      for (const ExampleSpec& e : examples) count += e.symbol == found->symbols[s];
      std::printf("%s: %zu example(s), reference cost %.3f (%s), %zu proposal(s)\n",
                  found->symbols[s].c_str(), count, found->references[s],
                  found->references_measured[s] ? "measured between the examples"
                                                : "default: a single example",
                  per_symbol[found->symbols[s]]);
    }
    std::printf("searched %zu take(s) by example: %s%s\n", found->takes.size(),
                Summary(total).c_str(),
                found->failed.empty()
                    ? ""
                    : (", " + std::to_string(found->failed.size()) + " take(s) failed").c_str());
  }
  return found->failed.empty() ? kExitOk : kExitFailure;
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
  ClipStore store(library, context.Author(), context.track);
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
  if (args.method == "examples") return RunExampleSegmenter(library, context, args);
  if (!args.symbols.empty() || !args.examples.empty())
    return ReportError(UsageError("--symbol and --example are for --method examples"));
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
  ClipStore store(library, context.Author(), context.track);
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
                   "labels (a label track FILE: CSV, JSON rows or BABEL JSON), examples (segments "
                   "like example clips, any symbol: --symbol, --example)")
      ->check(CLI::IsMember({"contacts", "speed", "labels", "examples"}))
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
  segment
      ->add_option("--symbol", args->symbols,
                   "examples: search for this symbol (repeatable); its confirmed clips are the "
                   "examples unless --example names them")
      ->allow_extra_args(false);
  segment
      ->add_option("--example", args->examples,
                   "examples: an example clip, clip:N or take:N:FIRST-END (with one --symbol); "
                   "repeatable")
      ->allow_extra_args(false);
  segment
      ->add_option("--max-examples", args->max_examples,
                   "examples: at most this many confirmed clips per symbol (the first confirmed)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  segment
      ->add_option("--min-confidence", args->search.min_confidence,
                   "examples: drop proposals below this confidence (1 = as close as two examples "
                   "can be, 0.61 = as close as they are on average)")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
  segment->add_flag("--json", args->json,
                    "examples: print the examples, symbols and proposals as JSON");
  segment->add_flag("--allow-overlaps", args->allow_overlaps,
                    "labels: rows of one take may overlap");
  segment->add_flag(
      "--replace", args->replace,
      "Remove every earlier proposal of the takes, even where the new clips leave frames uncovered "
      "(default: an earlier proposal goes only where the new clips cover all of it)");
  // Rule-label speeds are froude_speed = v / sqrt(g · leg length): 1.0 is 2.9 m/s for 0.86 m legs.
  segment
      ->add_option("--idle-froude", args->rules.idle_froude_speed,
                   "Rule labels: idle below this speed, in v / sqrt(g · leg length)")
      ->capture_default_str();
  segment
      ->add_option("--run-froude", args->rules.run_froude_speed,
                   "Rule labels: a run from this speed even without flight, v / sqrt(g L)")
      ->capture_default_str();
  segment
      ->add_option("--clear-run-froude", args->rules.clear_run_froude_speed,
                   "Rule labels: a session whose runs cannot be split runs below this speed")
      ->capture_default_str();
  segment
      ->add_option("--clear-dash-froude", args->rules.clear_dash_froude_speed,
                   "Rule labels: ... and dashes above it; between the two: run/dash?")
      ->capture_default_str();
  segment
      ->add_option("--min-speed-ratio", args->rules.min_speed_ratio,
                   "Rule labels: a session's dashes are at least this many times as fast as its "
                   "runs")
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
