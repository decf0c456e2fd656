#include "board/board_files.h"

#include <algorithm>

#include "board/zip_archive.h"

namespace mogra {
namespace {

const char* MimeOf(const std::string& name) {
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".glb")) return "model/gltf-binary";
  if (ends(".json")) return "application/json";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".zip")) return "application/zip";
  if (ends(".bvh")) return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace

std::vector<std::string> BoardFileNames(const BoardResult& result) {
  std::vector<std::string> names = SynthesisFileNames(result.outcome);
  names.push_back("bvh.zip");
  names.push_back("diagram.json");
  return names;
}

Result<BoardFile> BoardFileOf(const BoardResult& result, const Grammar& grammar,
                              const std::string& name) {
  BoardFile file{name, MimeOf(name), {}};
  if (name == "scene.glb" && !result.scene_glb.empty()) {
    file.bytes = result.scene_glb;
    return file;
  }
  if (name == "diagram.json") {
    file.bytes = result.diagram_text;
    return file;
  }
  if (name == "bvh.zip") {
    std::vector<std::string> texts;
    std::vector<std::string> names;
    for (const std::string& n : SynthesisFileNames(result.outcome)) {
      if (n.size() < 4 || n.compare(n.size() - 4, 4, ".bvh") != 0) continue;
      auto bytes = SynthesisFileBytes(n, grammar, result.outcome);
      if (!bytes.ok()) return bytes.error();
      texts.push_back(std::move(bytes.value()));
      names.push_back(n);
    }
    std::vector<ZipEntry> entries;
    for (size_t i = 0; i < names.size(); ++i) entries.push_back({names[i], texts[i]});
    auto zip = ZipArchive(entries, std::chrono::system_clock::to_time_t(result.finished));
    if (!zip.ok()) return zip.error();
    file.bytes = std::move(zip.value());
    return file;
  }
  const std::vector<std::string> names = SynthesisFileNames(result.outcome);
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    return MakeError(ErrorCode::kNotFound, "no file '" + name +
                                               "' in this run (files: scene.glb, "
                                               "bvh.zip, court.svg, report.json, state.json, "
                                               "diagram.json, <player>.bvh)");
  }
  auto bytes = SynthesisFileBytes(name, grammar, result.outcome);
  if (!bytes.ok()) return bytes.error();
  file.bytes = std::move(bytes.value());
  return file;
}

}  // namespace mogra
