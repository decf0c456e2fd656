// init, takes, info.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "cli/context.h"
#include "cli/json_output.h"
#include "cli/output.h"
#include "db/records_json.h"
#include "db/schema.h"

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

int RunTakes(const Context& context, bool json) {
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  auto takes = library->ListTakes();
  if (!takes) return ReportError(takes.error());
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const TakeRecord& take : *takes) out.push_back(TakeJson(take));
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  Table table({"ID", "NAME", "FRAMES", "FPS", "SECONDS", "JOINTS", "UNIT", "PERFORMER", "SESSION"});
  for (const TakeRecord& take : *takes) {
    table.AddRow({"take:" + std::to_string(take.id), take.name, std::to_string(take.frames),
                  FormatFixed(1.0 / take.frame_time, 1),
                  FormatFixed(take.frames * take.frame_time, 2), std::to_string(take.joint_count),
                  take.unit, take.performer.value_or("-"), take.session.value_or("-")});
  }
  std::fputs(table.Render({2, 3, 4, 5}).c_str(), stdout);
  std::printf("%zu take(s)\n", takes->size());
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
  std::printf("  imported     %s\n", take->imported_at.c_str());
  if (!warnings->empty()) {
    std::printf("  lenient      %zu warning(s) accepted by import --lenient:\n", warnings->size());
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
    std::string init_path, info_ref;
    bool takes_json = false, info_json = false;
  };
  auto options =
      std::make_shared<Options>();  // shared with the callbacks, lives as long as they do

  auto* init = app.add_subcommand("init", "Create an empty database (a directory)");
  init->add_option("path", options->init_path,
                   "Database directory to create (default: --db, $MOGRA_DB or ./motion.mogra)");
  init->callback([&context, options] {
    context.run = [&context, options] { return RunInit(context, options->init_path); };
  });

  auto* takes = app.add_subcommand("takes", "List the takes in the database");
  takes->add_flag("--json", options->takes_json, "Print JSON instead of a table");
  takes->callback([&context, options] {
    context.run = [&context, options] { return RunTakes(context, options->takes_json); };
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
