// Test helper: exports the first take of a BVH file as .glb, .csv and/or .bvh, and prints the
// take's shape so the validator and Blender checks know what to expect. Stands in for the CLI
// in tests/importers/*.cmake until `mogra export` exists.
//
//   export_glb_tool INPUT.bvh [--glb OUT.glb] [--csv OUT.csv] [--bvh OUT.bvh]
//
// Prints "joints=N frames=F frame_time=T fps=R" on success; exits 1 with a message otherwise.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"
#include "importers/bvh_writer.h"
#include "importers/csv_writer.h"
#include "importers/gltf_writer.h"

namespace {

struct Arguments {
  std::string input, glb, csv, bvh;
};

bool ParseArguments(int argc, char** argv, Arguments& out) {
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--glb") == 0 && has_value) {
      out.glb = argv[++i];
    } else if (std::strcmp(argv[i], "--csv") == 0 && has_value) {
      out.csv = argv[++i];
    } else if (std::strcmp(argv[i], "--bvh") == 0 && has_value) {
      out.bvh = argv[++i];
    } else if (argv[i][0] != '-' && out.input.empty()) {
      out.input = argv[i];
    } else {
      return false;
    }
  }
  return !out.input.empty();
}

int Fail(const std::string& what, const mogra::Error& error) {
  std::fprintf(stderr, "export_glb_tool: %s: %s\n", what.c_str(), error.message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (!ParseArguments(argc, argv, args)) {
    std::fprintf(stderr,
                 "usage: export_glb_tool INPUT.bvh [--glb OUT.glb] [--csv OUT.csv] "
                 "[--bvh OUT.bvh]\n");
    return 2;
  }
  auto raw = mogra::ReadBvhFile(args.input);
  if (!raw) return Fail(args.input, raw.error());
  const std::string stem = std::filesystem::path(args.input).stem().string();
  auto takes = mogra::BuildTakes(*raw, stem);
  if (!takes) return Fail(args.input, takes.error());
  const mogra::Take& take = takes->front();

  if (!args.glb.empty()) {
    const mogra::Status status =
        mogra::WriteGltfFile(args.glb, take.skeleton, take.motion, {.name = take.name});
    if (!status) return Fail(args.glb, status.error());
  }
  if (!args.csv.empty()) {
    const mogra::Status status = mogra::WritePositionsCsvFile(args.csv, take.skeleton, take.motion);
    if (!status) return Fail(args.csv, status.error());
  }
  if (!args.bvh.empty()) {
    // The file's own unit, so the round trip looks like the source to Blender.
    const mogra::Status status =
        mogra::WriteBvhFile(args.bvh, take.skeleton, take.motion, take.units.metres_per_unit);
    if (!status) return Fail(args.bvh, status.error());
  }
  const double fps = take.motion.frame_time() > 0.0 ? 1.0 / take.motion.frame_time() : 0.0;
  std::printf("joints=%u frames=%u frame_time=%.17g fps=%.17g\n", take.skeleton.joint_count(),
              take.motion.frame_count(), take.motion.frame_time(), fps);
  return 0;
}
