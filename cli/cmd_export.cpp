// export take:<id>|clip:<id> [--format bvh|gltf|csv] -o FILE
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
  bool parents = false;
};

// The format a file name asks for: .bvh, .glb or .gltf (glTF), .csv; empty for other names.
std::string FormatOfName(const std::string& path) {
  const size_t dot = path.find_last_of("./");
  if (dot == std::string::npos || path[dot] == '/') return "";
  std::string extension = path.substr(dot + 1);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == "bvh" || extension == "csv") return extension;
  if (extension == "glb" || extension == "gltf") return "gltf";
  return "";
}

// --format, else the extension; a --format that contradicts the extension is refused.
Result<std::string> ExportFormat(const ExportArgs& args) {
  const std::string named = args.format == "glb" ? "gltf" : args.format;
  const std::string implied = FormatOfName(args.output);
  if (named.empty() && implied.empty()) {
    return UsageError("cannot tell the format from '" + args.output +
                      "': end it in .bvh, .glb, .gltf or .csv, or give --format bvh|gltf|csv");
  }
  if (!named.empty() && !implied.empty() && named != implied) {
    return UsageError("--format " + args.format + " does not fit '" + args.output + "' (a " +
                      implied + " file name): change one of them");
  }
  return named.empty() ? implied : named;
}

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
  if (!args.output.empty() && args.output.back() == '/') {
    return ReportError(
        CheckOutputFile(args.output, false).error());  // a folder: say so before the format
  }
  auto format = ExportFormat(args);
  if (!format) return ReportError(format.error());
  std::optional<Clip> clip;
  std::optional<int64_t> id;
  if (args.ref.rfind("clip:", 0) == 0) {
    auto clip_id = ClipArg(args.ref);
    if (!clip_id) return ReportError(clip_id.error());
    auto found = ClipStore(*library, context.Author()).Get(*clip_id);
    if (!found) return ReportError(found.error());
    clip = *found;
    id = clip->take_id;
  } else if (auto take_id = ParseTakeRef(args.ref)) {
    id = *take_id;
  } else {
    return ReportError(UsageError(
        "expected take:<id> (or the take's number) or clip:<id>, found '" + args.ref + "'"));
  }
  auto record = library->GetTake(*id);
  if (!record) return ReportError(record.error());
  uint32_t first = 0, end = 0;
  if (clip) {
    if (!args.frames.empty())
      return ReportError(
          MakeError(ErrorCode::kInvalidInput, "usage: --frames applies to takes, not clips"));
    first = clip->first;
    end = clip->end;
  } else if (!ParseFrameRange(args.frames, record->frames, first, end)) {
    return ReportError(
        MakeError(ErrorCode::kInvalidInput, "usage: --frames expects FIRST:END within [0, " +
                                                std::to_string(record->frames) + "], found '" +
                                                args.frames + "'"));
  }
  double metres_per_unit = 1.0;
  if (args.units == "original") {
    metres_per_unit = record->unit_scale;
  } else if (auto unit = ParseLengthUnit(args.units)) {
    metres_per_unit = *unit;
  } else {
    return ReportError(MakeError(
        ErrorCode::kInvalidInput,
        "usage: --units expects original, m, cm, mm, in, ft, cmu or metres per unit, found '" +
            args.units + "'"));
  }
  if (*format != "bvh" && metres_per_unit != 1.0) {
    return ReportError(
        MakeError(ErrorCode::kInvalidInput,
                  "usage: --units applies to --format bvh only (glTF and CSV are metres)"));
  }
  if (Status output = CheckOutputFile(args.output, args.parents); !output)
    return ReportError(output.error());
  auto take = library->LoadTake(*id, first, end);
  if (!take) return ReportError(take.error());
  Status written;
  if (*format == "bvh") {
    written = WriteBvhFile(args.output, take->skeleton, take->motion, metres_per_unit);
  } else if (*format == "gltf") {
    written = WriteGltfFile(args.output, take->skeleton, take->motion, GltfOptions{take->name});
  } else {
    written = WritePositionsCsvFile(args.output, take->skeleton, take->motion);
  }
  if (!written) return ReportError(written.error());
  const char* container = *format != "gltf"             ? format->c_str()
                          : IsGltfTextPath(args.output) ? "glTF text, buffer embedded"
                                                        : "glTF binary";
  std::printf("wrote %s (%s%stake:%lld, frames [%u, %u), %s)\n", args.output.c_str(),
              clip ? args.ref.c_str() : "", clip ? " of " : "", static_cast<long long>(*id), first,
              end, container);
  return kExitOk;
}

}  // namespace

void RegisterExportCommand(CLI::App& app, Context& context) {
  auto args = std::make_shared<ExportArgs>();
  auto* command = app.add_subcommand(
      "export", "Write a take or clip as BVH, glTF (.glb/.gltf) or CSV of joint positions");
  command
      ->add_option("take", args->ref,
                   "take:<id> (or the take's number), or clip:<id> for the clip's frames")
      ->required();
  command
      ->add_option("--format,-f", args->format,
                   "bvh, gltf (a .glb file, or a text .gltf with its buffer embedded when the name "
                   "ends in .gltf) "
                   "or csv (global joint positions, metres); default: from the output's extension")
      ->check(CLI::IsMember({"bvh", "gltf", "glb", "csv"}));
  command->add_option("--output,-o", args->output, "Output file")->required();
  command->add_flag("--parents", args->parents, "Create the output's folder when it is missing");
  command
      ->add_option("--units", args->units,
                   "BVH length unit: original (the source file's), m, cm, mm, in, ft, cmu or "
                   "metres per unit")
      ->capture_default_str();
  command->add_option("--frames", args->frames,
                      "Frame range FIRST:END (end exclusive); default: all");
  command->callback(
      [&context, args] { context.run = [&context, args] { return RunExport(context, *args); }; });
}

}  // namespace mogra::cli
