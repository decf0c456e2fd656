// init, takes (the listing, and `takes meta`: a session's metadata from a CSV), info.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include "cli/context.h"
#include "cli/json_output.h"
#include "cli/output.h"
#include "core/file_io.h"
#include "db/records_json.h"
#include "db/schema.h"
#include "db/take_listing.h"
#include "db/take_metadata.h"
#include "grammars/mg_reader.h"

namespace mogra::cli {

nlohmann::json SkeletonJointsToJson(const Skeleton& skeleton) {
  nlohmann::json joints = nlohmann::json::array();
  for (uint32_t j = 0; j < skeleton.joint_count(); ++j) {
    nlohmann::json channels = nlohmann::json::array();
    for (ChannelType type : skeleton.channel_types(j)) channels.push_back(ChannelTypeName(type));
    const glm::vec3& o = skeleton.offset(j);
    joints.push_back(
        {{"index", j},
         {"name", skeleton.name(j)},
         {"parent", skeleton.parent(j) < 0 ? nlohmann::json()
                                           : nlohmann::json(skeleton.name(skeleton.parent(j)))},
         {"offset_m", {o.x, o.y, o.z}},
         {"channels", channels}});
  }
  return joints;
}

namespace {

int RunInit(const Context& context, const std::string& positional) {
  const std::string path = positional.empty() ? context.DatabasePath() : positional;
  auto library = Library::Create(path);
  if (!library) return ReportError(library.error());
  std::printf("created mogra database %s (schema version %d)\n", path.c_str(),
              LatestSchemaVersion());
  return kExitOk;
}

struct TakesArgs {
  std::string search, session, performer, status, sort = "id", grammar;
  bool has_session = false, has_performer = false, groups = false, json = false;
  size_t offset = 0, limit = 0;
};

std::string CountsText(const TakeStatusCounts& c, bool with_grammar) {
  std::string text = std::to_string(c.unlabelled) + " unlabelled, " + std::to_string(c.proposed) +
                     " proposed, " + std::to_string(c.confirmed) + " confirmed";
  if (with_grammar) text += " (" + std::to_string(c.invalid) + " invalid by the grammar)";
  return text;
}

int RunTakes(const Context& context, const TakesArgs& args) {
  TakeListQuery query;
  query.search = args.search;
  if (args.has_session) query.session = args.session;
  if (args.has_performer) query.performer = args.performer;
  auto status = ParseTakeStatusFilter(args.status);
  if (!status) return ReportError(UsageError(status.error().message));
  query.status = *status;
  auto order = ParseTakeOrder(args.sort);
  if (!order) {
    return ReportError(
        UsageError("unknown --sort '" + args.sort +
                   "': expected id, name, session, frames or date (-KEY: descending)"));
  }
  query.order = *order;
  query.offset = args.offset;
  query.limit = args.limit;
  // The grammar decides "parses" only when asked for (--grammar, or --status invalid): every
  // take of a locomotion database would be "invalid" by the basketball grammar.
  std::optional<Grammar> grammar;
  std::unique_ptr<EarleyParser> parser;
  if (!args.grammar.empty() || query.status.invalid) {
    auto loaded = LoadGrammar(args.grammar.empty() ? DefaultGrammarPath() : args.grammar);
    if (!loaded) return ReportError(loaded.error());
    grammar.emplace(std::move(*loaded));
    parser = std::make_unique<EarleyParser>(*grammar);
  }
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  auto page = ListTakePage(*library, query, parser.get());
  if (!page) return ReportError(page.error());
  if (args.json) {
    nlohmann::json out;
    if (args.groups) {
      out = TakeListPageJson(*page, args.offset, args.limit);
    } else {
      out = nlohmann::json::array();
      for (const TakeListRow& row : page->rows) out.push_back(TakeListRowJson(row));
    }
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  if (args.groups) {
    Table table(
        {"SESSION", "PERFORMER", "TAKES", "UNLABELLED", "PROPOSED", "CONFIRMED", "INVALID"});
    for (const TakeGroup& g : page->groups) {
      table.AddRow({g.session.value_or("-"), g.performer.value_or("-"),
                    std::to_string(g.counts.total()), std::to_string(g.counts.unlabelled),
                    std::to_string(g.counts.proposed), std::to_string(g.counts.confirmed),
                    parser ? std::to_string(g.counts.invalid) : "-"});
    }
    std::fputs(table.Render({2, 3, 4, 5, 6}).c_str(), stdout);
    std::printf("%zu group(s)\n", page->groups.size());
    return kExitOk;
  }
  Table table({"ID", "NAME", "FRAMES", "FPS", "SECONDS", "JOINTS", "UNIT", "PERFORMER", "SESSION",
               "DATE", "STATUS", "CLIPS"});
  for (const TakeListRow& row : page->rows) {
    const TakeRecord& take = row.take;
    std::string labelling = TakeStatusName(row.status);
    if (row.status == TakeStatus::kAllConfirmed && row.parses == false) labelling += ", invalid";
    table.AddRow({"take:" + std::to_string(take.id), take.name, std::to_string(take.frames),
                  FormatFixed(1.0 / take.frame_time, 1),
                  FormatFixed(take.frames * take.frame_time, 2), std::to_string(take.joint_count),
                  take.unit, take.performer.value_or("-"), take.session.value_or("-"),
                  take.date.value_or("-"), labelling,
                  std::to_string(row.confirmed) + "/" + std::to_string(row.clips)});
  }
  std::fputs(table.Render({2, 3, 4, 5, 11}).c_str(), stdout);
  if (page->rows.size() == page->total) {
    std::printf("%zu take(s)", page->total);
  } else {
    std::printf("%zu of %zu take(s) (from %zu)", page->rows.size(), page->total, args.offset);
  }
  std::printf("; of those searched: %s\n", CountsText(page->counts, parser != nullptr).c_str());
  return kExitOk;
}

int RunTakesMeta(const Context& context, const std::string& file, bool dry_run, bool json) {
  auto text = ReadWholeFile(file);
  if (!text) return ReportError(text.error());
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  auto edits = ReadTakeMetadataCsv(*library, *text, file);
  if (!edits) return ReportError(edits.error());
  auto report =
      ApplyTakeMetadata(*library, *edits, dry_run, context.Author(), "takes meta " + file);
  if (!report) return ReportError(report.error());
  if (json) {
    nlohmann::json changes = nlohmann::json::array();
    for (const TakeMetadataChange& c : report->changes) {
      changes.push_back({{"take", RecordRef("take", c.take_id)},
                         {"name", c.take_name},
                         {"field", TakeFieldName(c.field)},
                         {"before", c.before ? nlohmann::json(*c.before) : nlohmann::json()},
                         {"after", c.after}});
    }
    nlohmann::json out = {{"file", file},
                          {"takes", report->takes_named},
                          {"takes_changed", report->takes_changed},
                          {"changes", changes},
                          {"dry_run", dry_run},
                          {"written", report->written}};
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  for (const TakeMetadataChange& c : report->changes) {
    std::printf("take:%lld %s  %s: %s -> %s\n", static_cast<long long>(c.take_id),
                c.take_name.c_str(), TakeFieldName(c.field), c.before.value_or("-").c_str(),
                c.after.c_str());
  }
  std::printf("%s: %zu take(s) named, %zu changed (%zu field(s))%s\n", file.c_str(),
              report->takes_named, report->takes_changed, report->changes.size(),
              dry_run ? "; dry run, nothing written" : "");
  return kExitOk;
}

int RunInfo(const Context& context, const std::string& ref, bool json) {
  const auto id = TakeArg(ref);
  if (!id) return ReportError(id.error());
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  auto take = library->GetTake(*id);
  if (!take) return ReportError(take.error());
  auto skeleton = library->LoadSkeleton(take->skeleton_id);
  if (!skeleton) return ReportError(skeleton.error());
  auto warnings = library->TakeWarnings(*id);
  if (!warnings) return ReportError(warnings.error());
  if (json) {
    nlohmann::json out = TakeJson(*take);
    out["import_warnings"] = *warnings;
    out["exr_path"] = library->TakeFilePath(*id);
    out["skeleton"] = SkeletonJointsToJson(*skeleton);
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("take:%lld  %s\n", static_cast<long long>(take->id), take->name.c_str());
  std::printf("  source       %s (root %u, %s, sha256 %s)\n", take->source_path.c_str(),
              take->source_root, FormatBytes(static_cast<uint64_t>(take->source_bytes)).c_str(),
              take->sha256.c_str());
  std::printf("  frames       %u at %.6g s (%.6g fps), %.3f s\n", take->frames, take->frame_time,
              RoundedFps(take->frame_time), take->frames * take->frame_time);
  std::printf("  unit         %s, %.9g m per file unit (%s)\n", take->unit.c_str(),
              take->unit_scale, take->unit_method.c_str());
  std::printf("  performer    %s\n  session      %s\n", take->performer.value_or("-").c_str(),
              take->session.value_or("-").c_str());
  std::printf("  stored       %s (%s), data sha256 %s\n", library->TakeFilePath(*id).c_str(),
              FormatBytes(static_cast<uint64_t>(take->exr_bytes)).c_str(),
              take->data_sha256.c_str());
  std::printf("  imported     %s from a %s file\n", take->imported_at.c_str(),
              take->format.c_str());
  if (!warnings->empty() && take->format == "bvh") {
    std::printf("  lenient      %zu warning(s) accepted by import --lenient:\n", warnings->size());
    for (const std::string& w : *warnings) std::printf("               %s\n", w.c_str());
  } else if (!warnings->empty()) {  // glTF, FBX: what the import approximated (docs/import.md)
    std::printf("  warnings     %zu approximation(s) at import:\n", warnings->size());
    for (const std::string& w : *warnings) std::printf("               %s\n", w.c_str());
  }
  std::printf("  skeleton     %u joints, %u channels, %zu end sites\n", skeleton->joint_count(),
              skeleton->channel_count(), skeleton->end_sites().size());
  Table table({"  #", "JOINT", "PARENT", "CHANNELS"});
  for (uint32_t j = 0; j < skeleton->joint_count(); ++j) {
    std::string channels;
    for (ChannelType type : skeleton->channel_types(j))
      channels += std::string(channels.empty() ? "" : " ") + std::string(ChannelTypeName(type));
    table.AddRow({"  " + std::to_string(j), skeleton->name(j),
                  skeleton->parent(j) < 0 ? "-" : skeleton->name(skeleton->parent(j)), channels});
  }
  std::fputs(table.Render({0}).c_str(), stdout);
  return kExitOk;
}

}  // namespace

void RegisterTakeCommands(CLI::App& app, Context& context) {
  struct Options {
    std::string init_path, info_ref, meta_file;
    bool info_json = false, meta_dry_run = false, meta_json = false;
    TakesArgs takes;
  };
  auto options =
      std::make_shared<Options>();  // shared with the callbacks, lives as long as they do

  auto* init = app.add_subcommand("init", "Create an empty database (a directory)");
  init->add_option("path", options->init_path,
                   "Database directory to create (default: --db, $MOGRA_DB or ./motion.mogra)");
  init->callback([&context, options] {
    context.run = [&context, options] { return RunInit(context, options->init_path); };
  });

  auto* takes = app.add_subcommand(
      "takes",
      "List the takes in the database, with their labelling status (takes meta: set "
      "performer, session and date from a CSV)");
  TakesArgs& t = options->takes;
  takes->add_option("--search,-q", t.search,
                    "Only takes whose name, source path, session or performer holds every word "
                    "(case-insensitive), or take:N");
  takes->add_option("--session", t.session, "Only this session ('' : takes with none)");
  takes->add_option("--performer", t.performer, "Only this performer ('' : takes with none)");
  takes->add_option("--status", t.status,
                    "unlabelled (no clip), proposed (a clip to review), confirmed (every clip), "
                    "invalid (a confirmed take the grammar rejects), todo (unlabelled,proposed); "
                    "comma-separated");
  takes->add_option("--sort", t.sort, "id, name, session, frames or date; -KEY descending")
      ->capture_default_str();
  takes->add_option("--offset", t.offset, "Skip this many takes (paging)");
  takes->add_option("--limit", t.limit, "At most this many takes (0: all)");
  takes->add_option("--grammar", t.grammar,
                    "Check each take's confirmed clips against this grammar (parses / invalid; "
                    "--status invalid uses " +
                        DefaultGrammarHelp() + ")");
  takes->add_flag("--groups", t.groups,
                  "Counts per session and performer instead of the takes (--json: the whole "
                  "page, as GET /api/takes/browse)");
  takes->add_flag("--json", t.json, "Print JSON instead of a table");
  auto* meta = takes->add_subcommand(
      "meta",
      "Set the performer, session and capture date of takes from a CSV (header: take or "
      "file, then performer, session, date); all rows or none");
  meta->add_option("file", options->meta_file, "CSV file")->required();
  meta->add_flag("--dry-run", options->meta_dry_run, "Check and show the changes; write nothing");
  meta->add_flag("--json", options->meta_json, "Print JSON");
  meta->callback([&context, options] {
    context.run = [&context, options] {
      return RunTakesMeta(context, options->meta_file, options->meta_dry_run, options->meta_json);
    };
  });
  takes->callback([&context, options, takes, meta] {
    if (meta->parsed()) return;  // `takes meta` runs instead
    options->takes.has_session = takes->count("--session") > 0;
    options->takes.has_performer = takes->count("--performer") > 0;
    context.run = [&context, options] { return RunTakes(context, options->takes); };
  });

  auto* info = app.add_subcommand("info", "Show one take: source, units, storage and skeleton");
  info->add_option("take", options->info_ref, "take:<id> (or the take's number)")->required();
  info->add_flag("--json", options->info_json, "Print JSON");
  info->callback([&context, options] {
    context.run = [&context, options] {
      return RunInfo(context, options->info_ref, options->info_json);
    };
  });
}

}  // namespace mogra::cli
