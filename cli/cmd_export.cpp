// export take:<id> --format bvh|gltf|csv -o FILE
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "cli/context.h"
#include "cli/output.h"
#include "core/units.h"
#include "db/clips.h"
#include "importers/bvh_writer.h"
#include "importers/csv_writer.h"
#include "importers/gltf_writer.h"

namespace mogra::cli {
namespace {

struct ExportArgs {
  std::string ref, format, output, units = "m", frames;
};

// "A:B" (end exclusive), "A:" or ":B".
bool ParseFrameRange(const std::string& text, uint32_t frames, uint32_t& first, uint32_t& end) {
  first = 0;
  end = frames;
  if (text.empty()) return true;
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    if (colon > 0) first = static_cast<uint32_t>(std::stoul(text.substr(0, colon)));
    if (colon + 1 < text.size()) end = static_cast<uint32_t>(std::stoul(text.substr(colon + 1)));
  } catch (const std::exception&) {
    return false;
  }
  return first < end && end <= frames;
}

int RunExport(const Context& context, const ExportArgs& args) {
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  // A clip exports as its take restricted to the clip's frames.
  std::optional<Clip> clip;
  std::optional<int64_t> id = ParseTakeRef(args.ref);
  if (!id && args.ref.rfind("clip:", 0) == 0) {
    if (auto clip_id = ParseClipRef(args.ref)) {
      auto found = ClipStore(*library, context.Author()).Get(*clip_id);
      if (!found) return ReportError(found.error());
      clip = *found;
      id = clip->take_id;
    }
  }
  if (!id) {
    return ReportError(MakeError(ErrorCode::kInvalidInput, "usage: expected take:<id> or clip:<id>, found '" + args.ref + "'"));
  }
  auto record = library->GetTake(*id);
  if (!record) return ReportError(record.error());
  uint32_t first = 0, end = 0;
  if (clip) {
    if (!args.frames.empty()) return ReportError(MakeError(ErrorCode::kInvalidInput, "usage: --frames applies to takes, not clips"));
    first = clip->first;
    end = clip->end;
  } else if (!ParseFrameRange(args.frames, record->frames, first, end)) {
    return ReportError(MakeError(ErrorCode::kInvalidInput, "usage: --frames expects FIRST:END within [0, " +
                                                               std::to_string(record->frames) + "], found '" +
                                                               args.frames + "'"));
  }
  double metres_per_unit = 1.0;
  if (args.units == "original") {
    metres_per_unit = record->unit_scale;
  } else if (auto unit = ParseLengthUnit(args.units)) {
    metres_per_unit = *unit;
  } else {
    return ReportError(MakeError(ErrorCode::kInvalidInput,
                                 "usage: --units expects original, m, cm, mm, in, ft, cmu or metres per unit, found '" +
                                     args.units + "'"));
  }
  if (args.format != "bvh" && metres_per_unit != 1.0) {
    return ReportError(MakeError(ErrorCode::kInvalidInput, "usage: --units applies to --format bvh only (glTF and CSV are metres)"));
  }
  auto take = library->LoadTake(*id, first, end);
  if (!take) return ReportError(take.error());
  // Like most exporters, create the output's folder when it is missing.
  if (const auto parent = std::filesystem::path(args.output).parent_path(); !parent.empty()) {
    std::error_code ignored;  // a failure shows up as the write's own error, with the path
    std::filesystem::create_directories(parent, ignored);
  }
  Status written;
  if (args.format == "bvh") {
    written = WriteBvhFile(args.output, take->skeleton, take->motion, metres_per_unit);
  } else if (args.format == "gltf" || args.format == "glb") {
    written = WriteGltfFile(args.output, take->skeleton, take->motion, GltfOptions{take->name});
  } else {
    written = WritePositionsCsvFile(args.output, take->skeleton, take->motion);
  }
  if (!written) return ReportError(written.error());
  std::printf("wrote %s (%s%stake:%lld, frames %u..%u, %s)\n", args.output.c_str(), clip ? args.ref.c_str() : "",
              clip ? " of " : "", static_cast<long long>(*id), first, end, args.format.c_str());
  return kExitOk;
}

}  // namespace

void RegisterExportCommand(CLI::App& app, Context& context) {
  auto args = std::make_shared<ExportArgs>();
  auto* command = app.add_subcommand("export", "Write a take or clip as BVH, glTF (.glb) or CSV of joint positions");
  command->add_option("take", args->ref, "take:<id>, or clip:<id> for the clip's frames")->required();
  command->add_option("--format,-f", args->format, "bvh, gltf (binary .glb) or csv (global joint positions, metres)")
      ->required()
      ->check(CLI::IsMember({"bvh", "gltf", "glb", "csv"}));
  command->add_option("--output,-o", args->output, "Output file")->required();
  command->add_option("--units", args->units,
                      "BVH length unit: original (the source file's), m, cm, mm, in, ft, cmu or metres per unit")
      ->capture_default_str();
  command->add_option("--frames", args->frames, "Frame range FIRST:END (end exclusive); default: all");
  command->callback([&context, args] { context.run = [&context, args] { return RunExport(context, *args); }; });
}

}  // namespace mogra::cli
