// clip add|split|merge|trim|rm|show, label, confirm, undo, query, stats, log.
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "cli/suggest.h"
#include "cli/symbols.h"
#include "core/json_nesting.h"
#include "db/annotation_log.h"
#include "db/clips.h"
#include "db/records_json.h"

namespace mogra::cli {
namespace {

struct ClipArgs {
  std::string take, clip, clip_b, symbol, performer, status, has_event, related, take_filter;
  std::vector<std::string> clips, tags;
  uint32_t first = 0, end = 0, frame = 0, min_frames = 0, max_frames = 0;
  int64_t expect_version = 0;
  double above = -1.0;
  size_t limit = 20;
  bool confirm = false, json = false, propagate = false, anyone = false;
  uint32_t k = 5;
  std::string reference = "facing";
  std::string grammar = DefaultGrammarPath();  // whose terminals a label is checked against
};

Error Usage(const std::string& message) {
  return UsageError(message);
}

}  // namespace

int RunPropagate(Library& library, const std::string& who, const std::optional<std::string>& track,
                 uint32_t k, const std::string& reference);

namespace {

// A row of the annotation log as JSON (it is SQLite's json_object text); text that is not
// JSON, or nests too deep, is shown as the string it is.
nlohmann::json LoggedRow(const std::optional<std::string>& text) {
  if (!text) return nlohmann::json();
  nlohmann::json row = CheckJsonNesting(*text, "annotation log").ok()
                           ? nlohmann::json::parse(*text, nullptr, false)
                           : nlohmann::json(nlohmann::json::value_t::discarded);
  return row.is_discarded() ? nlohmann::json(*text) : row;
}

Result<int64_t> ClipId(const std::string& ref) {
  return ClipArg(ref);
}
Result<int64_t> TakeId(const std::string& ref) {
  return TakeArg(ref);
}

std::optional<int64_t> Expected(const ClipArgs& args) {
  return args.expect_version > 0 ? std::optional<int64_t>(args.expect_version) : std::nullopt;
}

void PrintClips(const std::vector<Clip>& clips, bool json) {
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const Clip& clip : clips) out.push_back(ClipJson(clip));
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  Table table(
      {"CLIP", "TAKE", "FIRST", "END", "FRAMES", "SYMBOL", "STATUS", "CONF", "VERSION", "ORIGIN"});
  for (const Clip& clip : clips) {
    table.AddRow({"clip:" + std::to_string(clip.id), "take:" + std::to_string(clip.take_id),
                  std::to_string(clip.first), std::to_string(clip.end),
                  std::to_string(clip.frames()), clip.symbol, clip.status,
                  clip.confidence ? FormatFixed(*clip.confidence, 2) : "-",
                  std::to_string(clip.row_version), clip.origin.value_or("-")});
  }
  std::fputs(table.Render({2, 3, 4, 7, 8}).c_str(), stdout);
  std::printf("%zu clip(s)\n", clips.size());
}

int Report(const Result<Clip>& clip, const char* what) {
  if (!clip) return ReportError(clip.error());
  std::printf("%s clip:%lld  take:%lld [%u, %u) %s %s (version %lld)\n", what,
              static_cast<long long>(clip->id), static_cast<long long>(clip->take_id), clip->first,
              clip->end, clip->symbol.c_str(), clip->status.c_str(),
              static_cast<long long>(clip->row_version));
  return kExitOk;
}

int RunAdd(Library& library, const Context& context, const ClipArgs& args) {
  auto take = TakeId(args.take);
  if (!take) return ReportError(take.error());
  NewClip clip;
  clip.take_id = *take;
  clip.first = args.first;
  clip.end = args.end;
  clip.symbol = args.symbol;
  clip.status = args.confirm ? kConfirmed : kProposed;
  clip.tags = args.tags;
  clip.origin = "manual";
  if (!args.performer.empty()) clip.performer = args.performer;
  ClipStore store(library, context.Author(), context.track);
  WarnUnknownSymbol(store, args.symbol, args.grammar);
  return Report(store.Add(clip), "added");
}

int RunSplit(Library& library, const Context& context, const ClipArgs& args) {
  auto id = ClipId(args.clip);
  if (!id) return ReportError(id.error());
  auto halves =
      ClipStore(library, context.Author(), context.track).Split(*id, args.frame, Expected(args));
  if (!halves) return ReportError(halves.error());
  Report(halves->first, "kept");
  return Report(halves->second, "added");
}

int RunMerge(Library& library, const Context& context, const ClipArgs& args) {
  auto a = ClipId(args.clip);
  auto b = ClipId(args.clip_b);
  if (!a) return ReportError(a.error());
  if (!b) return ReportError(b.error());
  return Report(ClipStore(library, context.Author(), context.track).Merge(*a, *b), "merged into");
}

int RunTrim(Library& library, const Context& context, const ClipArgs& args) {
  auto id = ClipId(args.clip);
  if (!id) return ReportError(id.error());
  return Report(ClipStore(library, context.Author(), context.track)
                    .Trim(*id, args.first, args.end, Expected(args)),
                "trimmed");
}

int RunRemove(Library& library, const Context& context, const ClipArgs& args) {
  auto id = ClipId(args.clip);
  if (!id) return ReportError(id.error());
  if (Status removed =
          ClipStore(library, context.Author(), context.track).Remove(*id, Expected(args));
      !removed) {
    return ReportError(removed.error());
  }
  std::printf("removed clip:%lld (mogra undo brings it back)\n", static_cast<long long>(*id));
  return kExitOk;
}

std::string OrDash(const std::optional<std::string>& text) {
  return text ? *text : "-";
}

int RunShow(Library& library, const Context& context, const ClipArgs& args) {
  auto id = ClipId(args.clip);
  if (!id) return ReportError(id.error());
  ClipStore store(library, context.Author(), context.track);
  auto clip = store.Get(*id);
  if (!clip) return ReportError(clip.error());
  auto take = library.GetTake(clip->take_id);
  auto events = store.EventsOf(clip->take_id, clip->first, clip->end);
  auto relations = store.RelationsOf(*id);
  if (!take) return ReportError(take.error());
  if (!events) return ReportError(events.error());
  if (!relations) return ReportError(relations.error());
  if (args.json) {
    nlohmann::json out = ClipJson(*clip);
    out["events"] = nlohmann::json::array();
    for (const Event& e : *events) out["events"].push_back(EventJson(e));
    out["relations"] = nlohmann::json::array();
    for (const Relation& r : *relations) out["relations"].push_back(RelationJson(r));
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("clip:%lld  take:%lld (%s)  frames [%u, %u): %u frames, %s s\n",
              static_cast<long long>(clip->id), static_cast<long long>(clip->take_id),
              take->name.c_str(), clip->first, clip->end, clip->frames(),
              FormatFixed(clip->frames() * take->frame_time, 2).c_str());
  std::printf(
      "  symbol     %s (%s%s)\n", clip->symbol.c_str(), clip->status.c_str(),
      clip->confidence ? (", confidence " + FormatFixed(*clip->confidence, 2)).c_str() : "");
  std::printf("  performer  %s%s\n", OrDash(clip->Performer()).c_str(),
              !clip->performer && clip->take_performer ? " (the take's)" : "");
  std::string tags;
  for (const std::string& tag : clip->tags) tags += (tags.empty() ? "" : ", ") + tag;
  std::printf("  tags       %s\n", tags.empty() ? "-" : tags.c_str());
  std::printf("  origin     %s\n", OrDash(clip->origin).c_str());
  std::printf("  track      %s\n", TrackName(clip->annotator).c_str());
  std::printf("  version    %lld (created %s, updated %s)\n",
              static_cast<long long>(clip->row_version), clip->created_at.c_str(),
              clip->updated_at.c_str());
  std::printf("events (%zu)\n", events->size());
  for (const Event& e : *events) {
    std::printf("  event:%lld  frame %u  %s\n", static_cast<long long>(e.id), e.frame,
                e.kind.c_str());
  }
  std::printf("relations (%zu)\n", relations->size());
  for (const Relation& r : *relations) std::printf("  %s\n", FormatRelation(r).c_str());
  return kExitOk;
}

int RunLabel(Library& library, const Context& context, const ClipArgs& args) {
  if (args.propagate) {
    if (!args.clip.empty())
      return ReportError(Usage("give clip:<id> SYMBOL or --propagate, not both"));
    return RunPropagate(library, context.Author(), context.track, args.k, args.reference);
  }
  if (args.clip.empty() || args.symbol.empty())
    return ReportError(Usage("label expects clip:<id> SYMBOL, or --propagate"));
  auto id = ClipId(args.clip);
  if (!id) return ReportError(id.error());
  ClipStore store(library, context.Author(), context.track);
  auto before = store.Get(*id);
  if (!before) return ReportError(before.error());
  WarnUnknownSymbol(store, args.symbol, args.grammar);
  auto labelled = store.Label(*id, args.symbol, args.confirm, Expected(args));
  if (labelled && labelled->row_version == before->row_version)
    return Report(labelled, "nothing to change:");
  return Report(labelled, "labelled");
}

int RunConfirm(Library& library, const Context& context, const ClipArgs& args) {
  ClipStore store(library, context.Author(), context.track);
  Result<ConfirmResult> confirmed = ConfirmResult{};
  if (args.above >= 0.0) {
    if (!args.clips.empty()) return ReportError(Usage("give clip:<id>… or --above, not both"));
    confirmed = store.ConfirmAbove(args.above);
  } else {
    std::vector<ClipAtVersion> ids;
    for (const std::string& ref : args.clips) {
      auto id = ClipId(ref);
      if (!id) return ReportError(id.error());
      ids.push_back({*id, args.clips.size() == 1 ? Expected(args) : std::nullopt});
    }
    if (ids.empty()) return ReportError(Usage("confirm expects clip:<id>… or --above CONFIDENCE"));
    if (ids.size() > 1 && Expected(args))
      return ReportError(Usage("--expect-version needs exactly one clip"));
    confirmed = store.Confirm(ids);
  }
  if (!confirmed) return ReportError(confirmed.error());
  if (confirmed->clips.empty()) {
    std::printf("no proposed clip has a confidence of %s or more: nothing to confirm\n",
                FormatFixed(args.above, 2).c_str());
    return kExitOk;
  }
  if (confirmed->newly_confirmed == 0) {
    const std::string which =
        confirmed->clips.size() == 1
            ? "clip:" + std::to_string(confirmed->clips[0].id) + " was"
            : "all " + std::to_string(confirmed->clips.size()) + " clips were";
    std::printf("nothing to confirm: %s already confirmed (unchanged)\n", which.c_str());
    return kExitOk;
  }
  std::printf("confirmed %zu clip(s)", confirmed->newly_confirmed);
  if (confirmed->already_confirmed())
    std::printf("; %zu already confirmed, unchanged", confirmed->already_confirmed());
  std::printf("\n");
  return kExitOk;
}

int RunUndo(Library& library, const Context& context, bool anyone) {
  auto undone =
      UndoLastBatch(library, context.Author(), anyone ? UndoScope::kAnyone : UndoScope::kOwn);
  if (!undone) return ReportError(undone.error());
  std::printf("undid '%s' by %s at %s (%zu row(s) restored)\n", undone->command.c_str(),
              undone->who.c_str(), undone->at.c_str(), undone->rows);
  return kExitOk;
}

// Why a query found nothing, when a filter names something no clip has: a note on stderr, with
// the nearest existing name.
void NoteEmptyQuery(ClipStore& store, const ClipQuery& query, const std::string& grammar) {
  auto note = [](const char* what, const std::string& value,
                 const std::vector<std::string>& known) {
    if (std::find(known.begin(), known.end(), value) != known.end()) return;
    const auto guess = Nearest(value, known);
    std::fprintf(stderr, "mogra: note: no clip has %s '%s'%s\n", what, value.c_str(),
                 guess ? (" (did you mean " + *guess + "?)").c_str() : "");
  };
  if (query.symbol) note("symbol", *query.symbol, LoadKnownSymbols(store, grammar).used);
  auto all = store.Find({});
  if (!all) return;
  std::vector<std::string> performers;
  for (const Clip& clip : *all) {
    if (clip.Performer()) performers.push_back(*clip.Performer());
  }
  if (query.performer) note("performer", *query.performer, performers);
  auto events = store.FindEvents({});
  if (query.has_event && events) {
    std::vector<std::string> kinds;
    for (const Event& e : *events) kinds.push_back(e.kind);
    note("an event of kind", *query.has_event, kinds);
  }
}

int RunQuery(Library& library, const Context& context, const ClipArgs& args) {
  ClipQuery query;
  if (!args.symbol.empty()) query.symbol = args.symbol;
  if (!args.status.empty()) query.status = args.status;
  if (!args.performer.empty()) query.performer = args.performer;
  if (!args.has_event.empty()) query.has_event = args.has_event;
  if (!args.related.empty()) query.related = args.related;
  if (args.min_frames) query.min_frames = args.min_frames;
  if (args.max_frames) query.max_frames = args.max_frames;
  if (!args.take_filter.empty()) {
    auto take = TakeId(args.take_filter);
    if (!take) return ReportError(take.error());
    if (auto record = library.GetTake(*take); !record) return ReportError(record.error());
    query.take_id = *take;
  }
  ClipStore store(library, context.Author(), context.track);
  auto clips = store.Find(query);
  if (!clips) return ReportError(clips.error());
  PrintClips(*clips, args.json);
  if (clips->empty()) NoteEmptyQuery(store, query, args.grammar);
  return kExitOk;
}

int RunStats(Library& library, const Context& context, bool json) {
  auto clips = ClipStore(library, context.Author(), context.track).Find({});
  if (!clips) return ReportError(clips.error());
  auto takes = library.ListTakes();
  if (!takes) return ReportError(takes.error());
  std::map<int64_t, double> frame_time;
  for (const TakeRecord& take : *takes) frame_time[take.id] = take.frame_time;
  struct Row {
    size_t clips = 0, confirmed = 0;
    double seconds = 0.0;
  };
  std::map<std::string, Row> rows;
  Row total;
  for (const Clip& clip : *clips) {
    for (Row* row : {&rows[clip.symbol], &total}) {
      ++row->clips;
      row->confirmed += clip.status == kConfirmed;
      row->seconds += clip.frames() * frame_time[clip.take_id];
    }
  }
  if (json) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [symbol, row] : rows) {
      out[symbol] = {{"clips", row.clips}, {"confirmed", row.confirmed}, {"seconds", row.seconds}};
    }
    std::printf("%s\n", nlohmann::json{{"symbols", out},
                                       {"clips", total.clips},
                                       {"confirmed", total.confirmed},
                                       {"seconds", total.seconds}}
                            .dump(2)
                            .c_str());
    return kExitOk;
  }
  Table table({"SYMBOL", "CLIPS", "CONFIRMED", "SECONDS"});
  for (const auto& [symbol, row] : rows) {
    table.AddRow({symbol, std::to_string(row.clips), std::to_string(row.confirmed),
                  FormatFixed(row.seconds, 1)});
  }
  table.AddRow({"total", std::to_string(total.clips), std::to_string(total.confirmed),
                FormatFixed(total.seconds, 1)});
  std::fputs(table.Render({1, 2, 3}).c_str(), stdout);
  std::printf("confirmed fraction: %.1f%% of %zu clip(s)\n",
              total.clips ? 100.0 * total.confirmed / total.clips : 0.0, total.clips);
  return kExitOk;
}

int RunLog(Library& library, const ClipArgs& args) {
  auto entries = ReadAnnotationLog(library, args.limit);
  if (!entries) return ReportError(entries.error());
  if (args.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const LogEntry& e : *entries) {
      out.push_back({{"batch", e.batch},
                     {"at", e.at},
                     {"who", e.who},
                     {"command", e.command},
                     {"entity", e.entity},
                     {"entity_id", e.entity_id},
                     {"ref", RecordRef(e.entity, e.entity_id)},
                     {"action", e.action},
                     {"old", LoggedRow(e.old_value)},
                     {"new", LoggedRow(e.new_value)}});
    }
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  Table table({"BATCH", "AT", "WHO", "COMMAND", "CHANGE"});
  for (const LogEntry& e : *entries) {
    table.AddRow({std::to_string(e.batch), e.at, e.who, e.command,
                  e.action + " " + e.entity + ":" + std::to_string(e.entity_id)});
  }
  std::fputs(table.Render({0}).c_str(), stdout);
  return kExitOk;
}

CLI::App* AddCommand(CLI::App& parent, Context& context, const std::string& name,
                     const std::string& help, std::function<int(Library&)> body) {
  return AddDatabaseCommand(parent, context, name, help, std::move(body));
}

void AddVersionOption(CLI::App* command, ClipArgs& args) {
  command->add_option("--expect-version", args.expect_version,
                      "Fail with a conflict unless the clip is still at this row version");
}

}  // namespace

void RegisterClipCommands(CLI::App& app, Context& context) {
  auto args = std::make_shared<ClipArgs>();
  const Context& c = context;
  auto* clip = app.add_subcommand("clip", "Add, split, merge, trim, remove or show clips");
  clip->require_subcommand(1);
  auto* add =
      AddCommand(*clip, context, "add", "Add a clip: frames [FIRST, END) of a take, with a symbol",
                 [args, &c](Library& l) { return RunAdd(l, c, *args); });
  add->add_option("take", args->take, "take:<id>")->required();
  add->add_option("first", args->first, "First frame")->required();
  add->add_option("end", args->end, "End frame (exclusive)")->required();
  add->add_option("symbol", args->symbol, "Terminal symbol, e.g. walk")->required();
  add->add_flag("--confirm", args->confirm, "Add it as confirmed (default: proposed)");
  add->add_option("--tag", args->tags, "Free tag (repeatable)");
  add->add_option("--performer", args->performer, "Performer (default: the take's)");
  add->add_option(
      "--grammar", args->grammar,
      "Warn when the symbol is not a terminal of this grammar (" + DefaultGrammarHelp() + ")");
  auto* split = AddCommand(*clip, context, "split",
                           "Split a clip at FRAME into [first, FRAME) and [FRAME, end)",
                           [args, &c](Library& l) { return RunSplit(l, c, *args); });
  split->add_option("clip", args->clip, "clip:<id>")->required();
  split->add_option("frame", args->frame, "Take frame inside the clip")->required();
  AddVersionOption(split, *args);
  auto* merge =
      AddCommand(*clip, context, "merge", "Merge two adjacent clips of one take and one symbol",
                 [args, &c](Library& l) { return RunMerge(l, c, *args); });
  merge->add_option("clip", args->clip, "clip:<id> (kept)")->required();
  merge->add_option("other", args->clip_b, "clip:<id> (absorbed)")->required();
  auto* trim = AddCommand(*clip, context, "trim", "Set a clip's range to [FIRST, END)",
                          [args, &c](Library& l) { return RunTrim(l, c, *args); });
  trim->add_option("clip", args->clip, "clip:<id>")->required();
  trim->add_option("first", args->first, "First frame")->required();
  trim->add_option("end", args->end, "End frame (exclusive)")->required();
  AddVersionOption(trim, *args);
  auto* rm = AddCommand(*clip, context, "rm", "Remove a clip (and its relations)",
                        [args, &c](Library& l) { return RunRemove(l, c, *args); });
  rm->add_option("clip", args->clip, "clip:<id>")->required();
  AddVersionOption(rm, *args);
  auto* show = AddCommand(*clip, context, "show", "Show a clip with its events and relations",
                          [args, &c](Library& l) { return RunShow(l, c, *args); });
  show->add_option("clip", args->clip, "clip:<id>")->required();
  show->add_flag("--json", args->json, "Print JSON");

  auto* label = AddCommand(app, context, "label",
                           "Set a clip's symbol, or propagate labels to proposed clips",
                           [args, &c](Library& l) { return RunLabel(l, c, *args); });
  label->add_option("clip", args->clip, "clip:<id>");
  label->add_option("symbol", args->symbol, "Terminal symbol");
  label->add_flag(
      "--propagate", args->propagate,
      "Relabel every proposed clip with the majority of its k nearest confirmed clips (kNN)");
  label->add_option("--k", args->k, "Neighbours for --propagate")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  label
      ->add_option(
          "--reference", args->reference,
          "--propagate: directions relative to the body (facing) or the capture's +Z (capture-z)")
      ->check(CLI::IsMember({"facing", "capture-z"}))
      ->capture_default_str();
  label->add_flag("--confirm", args->confirm, "Also confirm it");
  label->add_option("--grammar", args->grammar,
                    "Warn when the symbol is neither a terminal of this grammar nor the symbol of "
                    "a confirmed clip (" +
                        DefaultGrammarHelp() + ")");
  AddVersionOption(label, *args);
  auto* confirm = AddCommand(app, context, "confirm",
                             "Confirm clips, or every proposal at or above a confidence",
                             [args, &c](Library& l) { return RunConfirm(l, c, *args); });
  confirm->add_option("clips", args->clips, "clip:<id>…");
  confirm->add_option("--above", args->above, "Confirm proposed clips with confidence >= this")
      ->check(CLI::Range(0.0, 1.0));
  AddVersionOption(confirm, *args);
  auto* undo = AddCommand(
      app, context, "undo",
      "Revert your latest change to clips, events or relations (--who, $MOGRA_USER, login name)",
      [args, &c](Library& l) { return RunUndo(l, c, args->anyone); });
  undo->add_flag("--anyone", args->anyone, "Revert the latest change whoever made it");
  auto* query = AddCommand(app, context, "query", "List clips matching every filter given",
                           [args, &c](Library& l) { return RunQuery(l, c, *args); });
  query->add_option("--symbol", args->symbol, "Symbol");
  query->add_option("--status", args->status, "proposed or confirmed")
      ->check(CLI::IsMember({"proposed", "confirmed"}));
  query->add_option("--take", args->take_filter, "take:<id>");
  query->add_option("--performer", args->performer, "Performer");
  query->add_option("--has-event", args->has_event, "Only clips with an event of this kind inside");
  query->add_option("--related", args->related, "Only clips in a relation of this kind");
  query->add_option("--min-frames", args->min_frames, "At least this many frames");
  query->add_option("--max-frames", args->max_frames, "At most this many frames");
  query->add_flag("--json", args->json, "Print JSON");
  auto* stats = AddCommand(app, context, "stats",
                           "Clips per symbol with total duration (the paper's Table 1)",
                           [args, &c](Library& l) { return RunStats(l, c, args->json); });
  stats->add_flag("--json", args->json, "Print JSON");
  auto* log = AddCommand(app, context, "log", "The annotation log, newest first",
                         [args](Library& l) { return RunLog(l, *args); });
  log->add_option("--limit", args->limit, "How many entries")->capture_default_str();
  log->add_flag("--json", args->json, "Print JSON, with the rows before and after");
}

}  // namespace mogra::cli
