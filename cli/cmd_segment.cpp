// segment take:<id>…|--all --method contacts|speed|labels, labels export.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "annotate/label_track.h"
#include "annotate/rules.h"
#include "annotate/segment.h"
#include "body/body_joints.h"
#include "body/contacts.h"
#include "cli/context.h"
#include "cli/output.h"
#include "core/file_io.h"
#include "db/clips.h"

namespace mogra::cli {
namespace {

struct SegmentArgs {
  std::vector<std::string> takes;
  bool all = false, json = false, allow_overlaps = false;
  std::string method = "contacts", file, reference = "facing", format, status;
  double min_seconds = 0.5, max_seconds = 4.0;
  RuleOptions rules;  // thresholds of the rule labels, overridable from the command line
};

Result<std::vector<TakeRecord>> SelectTakes(Library& library, const SegmentArgs& args) {
  auto all = library.ListTakes();
  if (!all) return all.error();
  if (args.all) return all;
  if (args.takes.empty()) return MakeError(ErrorCode::kInvalidInput, "usage: give take:<id>… or --all");
  std::vector<TakeRecord> chosen;
  for (const std::string& ref : args.takes) {
    auto id = ParseTakeRef(ref);
    if (!id) return MakeError(ErrorCode::kInvalidInput, "usage: expected take:<id>, found '" + ref + "'");
    auto take = library.GetTake(*id);
    if (!take) return take.error();
    chosen.push_back(*take);
  }
  return chosen;
}

// Contact starts and ends as keyframe events; re-detection replaces them.
std::vector<Event> ContactEvents(int64_t take_id, const Contacts& contacts) {
  std::vector<Event> events;
  for (const auto& [foot, side] : {std::pair{&contacts.left, "left"}, std::pair{&contacts.right, "right"}}) {
    for (const ClipRange& interval : foot->intervals) {
      events.push_back({0, take_id, interval.first, std::string("contact_") + side, "contacts"});
      if (interval.end < foot->in_contact.size()) {
        events.push_back({0, take_id, interval.end, std::string("lift_") + side, "contacts"});
      }
    }
  }
  return events;
}

struct TakeSegmentation {
  std::vector<NewClip> clips;
  std::vector<Event> events;
};

Result<TakeSegmentation> SegmentTake(const Take& take, int64_t take_id, const SegmentArgs& args) {
  auto feet = FindFootJoints(take.skeleton);
  if (!feet) return feet.error();
  auto contacts = DetectContacts(take, *feet);
  if (!contacts) return contacts.error();
  std::vector<ClipRange> ranges;
  if (args.method == "contacts") {
    for (const HalfCycle& half : SegmentHalfCycles(*contacts, take.motion.frame_time())) ranges.push_back(half.range);
  } else {
    SpeedSegmentOptions options;
    options.min_seconds = args.min_seconds;
    options.max_seconds = args.max_seconds;
    auto cut = SegmentBySpeed(take, *feet, options);
    if (!cut) return cut.error();
    ranges = std::move(*cut);
  }
  auto track = ComputeBodyTrack(take, *feet);
  if (!track) return track.error();
  RuleOptions rules = args.rules;
  rules.reference = args.reference == "capture-z" ? DirectionReference::kCaptureZ : DirectionReference::kFacing;
  TakeSegmentation out;
  for (const LabelProposal& proposal : ProposeLabels(*track, *contacts, ranges, rules)) {
    NewClip clip;
    clip.take_id = take_id;
    clip.first = proposal.range.first;
    clip.end = proposal.range.end;
    clip.symbol = proposal.symbol;
    clip.confidence = proposal.confidence;
    clip.origin = "segment:" + args.method;
    if (clip.end > clip.first) out.clips.push_back(std::move(clip));
  }
  out.events = ContactEvents(take_id, *contacts);
  return out;
}

int RunMotionSegmenter(Library& library, const Context& context, const SegmentArgs& args) {
  auto takes = SelectTakes(library, args);
  if (!takes) return ReportError(takes.error());
  ClipStore store(library, context.Author());
  Progress progress("segmenting");
  SegmentResult total;
  size_t failed = 0, done = 0;
  for (const TakeRecord& record : *takes) {
    progress.Update(++done, takes->size());
    auto take = library.LoadTake(record.id);
    if (!take) return ReportError(take.error());
    auto segmentation = SegmentTake(*take, record.id, args);
    if (!segmentation) {
      progress.Finish();
      std::fprintf(stderr, "mogra: error: take:%lld (%s): %s\n", static_cast<long long>(record.id),
                   record.name.c_str(), segmentation.error().message.c_str());
      ++failed;
      continue;
    }
    const std::string command = "segment take:" + std::to_string(record.id) + " --method " + args.method;
    auto events = store.ReplaceEvents(record.id, {"contact_left", "contact_right", "lift_left", "lift_right"},
                                      segmentation->events, "contacts take:" + std::to_string(record.id));
    if (!events) return ReportError(events.error());
    auto result = store.ReplaceProposed(record.id, segmentation->clips, command);
    if (!result) return ReportError(result.error());
    total.added += result->added;
    total.removed_proposed += result->removed_proposed;
    total.kept_confirmed += result->kept_confirmed;
    total.skipped_overlapping += result->skipped_overlapping;
  }
  progress.Finish();
  std::printf("segmented %zu take(s) with %s: %zu clip(s) proposed, %zu earlier proposal(s) replaced, %zu confirmed "
              "clip(s) kept (%zu new clip(s) skipped for overlapping them)%s\n",
              takes->size() - failed, args.method.c_str(), total.added, total.removed_proposed, total.kept_confirmed,
              total.skipped_overlapping, failed ? (", " + std::to_string(failed) + " take(s) failed").c_str() : "");
  return failed ? kExitFailure : kExitOk;
}

std::vector<TakeInfo> TakeInfos(const std::vector<TakeRecord>& takes) {
  std::vector<TakeInfo> infos;
  for (const TakeRecord& take : takes) infos.push_back({take.id, take.name, take.frames, take.frame_time});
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
  std::map<int64_t, std::vector<NewClip>> per_take;
  for (const LabelRow& row : *rows) {
    NewClip clip;
    clip.take_id = row.take_id;
    clip.first = row.first;
    clip.end = row.end;
    clip.symbol = row.symbol;
    clip.origin = "labels:" + args.file;
    if (auto performer = row.extras.find("performer"); performer != row.extras.end()) clip.performer = performer->second;
    per_take[row.take_id].push_back(std::move(clip));
  }
  ClipStore store(library, context.Author());
  size_t added = 0, skipped = 0;
  for (const auto& [take_id, clips] : per_take) {
    auto result = store.ReplaceProposed(take_id, clips, "segment take:" + std::to_string(take_id) + " --method labels");
    if (!result) return ReportError(result.error());
    added += result->added;
    skipped += result->skipped_overlapping;
  }
  std::printf("applied %zu label row(s) from %s to %zu take(s) as proposed clips (%zu skipped: overlap a confirmed clip)\n",
              added, args.file.c_str(), per_take.size(), skipped);
  return kExitOk;
}

int RunSegment(Library& library, const Context& context, const SegmentArgs& args) {
  if (args.method == "labels") {
    if (args.file.empty()) return ReportError(MakeError(ErrorCode::kInvalidInput, "usage: --method labels needs FILE"));
    return RunLabelTrack(library, context, args);
  }
  return RunMotionSegmenter(library, context, args);
}

int RunLabelsExport(Library& library, const Context& context, const SegmentArgs& args) {
  auto takes = library.ListTakes();
  if (!takes) return ReportError(takes.error());
  std::optional<LabelFormat> format = args.format.empty() ? std::nullopt : LabelFormatFromName(args.format);
  if (!format) {
    const std::string ext = args.file.size() > 4 ? args.file.substr(args.file.size() - 4) : "";
    format = ext == ".csv" ? LabelFormat::kCsv : LabelFormat::kJson;
  }
  ClipQuery query;
  if (!args.status.empty()) query.status = args.status;
  auto clips = ClipStore(library, context.Author()).Find(query);
  if (!clips) return ReportError(clips.error());
  std::vector<LabelRow> rows;
  for (const Clip& clip : *clips) {
    LabelRow row;
    row.take_id = clip.take_id;
    row.first = clip.first;
    row.end = clip.end;
    row.symbol = clip.symbol;
    if (clip.performer) row.extras["performer"] = *clip.performer;
    rows.push_back(std::move(row));
  }
  auto text = WriteLabelTrack(rows, *format, TakeInfos(*takes));
  if (!text) return ReportError(text.error());
  if (Status written = WriteFileAtomically(args.file, *text); !written) return ReportError(written.error());
  std::printf("wrote %zu label row(s) to %s (%s)\n", rows.size(), args.file.c_str(),
              std::string(LabelFormatName(*format)).c_str());
  return kExitOk;
}

}  // namespace

void RegisterSegmentCommands(CLI::App& app, Context& context) {
  auto args = std::make_shared<SegmentArgs>();
  auto* segment = app.add_subcommand("segment", "Cut takes into proposed clips (confirmed clips are never replaced)");
  segment->add_option("takes", args->takes, "take:<id>…");
  segment->add_flag("--all", args->all, "Every take in the database");
  segment->add_option("--method", args->method,
                      "contacts (locomotion half cycles at foot contacts), speed (cuts at minima of body speed), "
                      "labels (a label track FILE: CSV, JSON rows or BABEL JSON)")
      ->check(CLI::IsMember({"contacts", "speed", "labels"}))
      ->capture_default_str();
  segment->add_option("--file,--labels", args->file, "Label track for --method labels");
  segment->add_option("--reference", args->reference,
                      "Walk direction relative to the body's facing, or to the capture's +Z (capture-z)")
      ->check(CLI::IsMember({"facing", "capture-z"}))
      ->capture_default_str();
  segment->add_option("--min-seconds", args->min_seconds, "speed: shortest clip")->capture_default_str();
  segment->add_option("--max-seconds", args->max_seconds, "speed: longest clip")->capture_default_str();
  segment->add_flag("--allow-overlaps", args->allow_overlaps, "labels: rows of one take may overlap");
  segment->add_option("--idle-speed", args->rules.idle_speed, "Rule labels: idle below this pelvis speed, m/s")
      ->capture_default_str();
  segment->add_option("--run-speed", args->rules.run_speed, "Rule labels: a run at this speed even without flight, m/s")
      ->capture_default_str();
  segment->add_option("--dash-speed", args->rules.dash_speed, "Rule labels: dash instead of run from this speed, m/s")
      ->capture_default_str();
  segment->add_option("--min-flight", args->rules.min_flight_fraction,
                      "Rule labels: share of a half cycle with no foot down that makes a run")
      ->capture_default_str();
  segment->add_option("--forward-degrees", args->rules.forward_degrees,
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
  auto* export_command = labels->add_subcommand("export", "Write clips as a label track (CSV, JSON rows or BABEL)");
  export_command->add_option("file", args->file, "Output file (.csv or .json)")->required();
  export_command->add_option("--format", args->format, "csv, json or babel (default: from the extension)")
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
