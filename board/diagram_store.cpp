#include "board/diagram_store.h"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "synth/diagram.h"

namespace mogra {

namespace fs = std::filesystem;

DiagramStore::DiagramStore(std::string directory) : directory_(std::move(directory)) {}

Status DiagramStore::CheckName(const std::string& name) {
  if (name.empty() || name.size() > 64)
    return MakeError(ErrorCode::kInvalidInput, "a diagram name has 1 to 64 characters");
  if (name[0] == '.')
    return MakeError(ErrorCode::kInvalidInput, "a diagram name does not start with '.'");
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == ' ' || c == '_' || c == '-' || c == '.')) {
      return MakeError(ErrorCode::kInvalidInput,
                       "a diagram name has letters, digits, space, '_', '-' and '.' only (found '" +
                           std::string(1, c) + "')");
    }
  }
  return Status::Ok();
}

std::string DiagramStore::Path(const std::string& name) const {
  return directory_ + "/" + name + ".json";
}

Result<std::vector<SavedDiagram>> DiagramStore::List() const {
  std::vector<SavedDiagram> out;
  std::error_code ec;
  if (!fs::exists(directory_, ec)) return out;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory_, ec)) {
    const fs::path& path = entry.path();
    if (path.extension() != ".json" || !entry.is_regular_file(ec)) continue;
    const std::string name = path.stem().string();
    if (!CheckName(name).ok()) continue;  // not ours (a temp file, a hand-made name)
    SavedDiagram saved;
    saved.name = name;
    saved.bytes = entry.file_size(ec);
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0) saved.modified = info.st_mtime;
    if (auto text = ReadWholeFile(path.string()); text.ok()) {
      const auto value = nlohmann::json::parse(text.value(), nullptr, false);
      if (value.is_object() && value.contains("name") && value["name"].is_string())
        saved.title = value["name"].get<std::string>();
    }
    out.push_back(std::move(saved));
  }
  if (ec) return MakeError(ErrorCode::kIo, SystemErrorMessage("cannot list", directory_));
  std::sort(out.begin(), out.end(),
            [](const SavedDiagram& a, const SavedDiagram& b) { return a.name < b.name; });
  return out;
}

Result<std::string> DiagramStore::Read(const std::string& name) const {
  if (Status s = CheckName(name); !s) return s.error();
  std::error_code ec;
  if (!fs::is_regular_file(Path(name), ec))
    return MakeError(ErrorCode::kNotFound, "no saved diagram '" + name + "'");
  return ReadWholeFile(Path(name));
}

Status DiagramStore::Save(const std::string& name, const std::string& text) {
  if (Status s = CheckName(name); !s) return s;
  if (auto diagram = ParseDiagram(text, name + ".json"); !diagram.ok()) return diagram.error();
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec) return MakeError(ErrorCode::kIo, "cannot create " + directory_ + ": " + ec.message());
  return WriteFileAtomically(Path(name), text);
}

Status DiagramStore::Remove(const std::string& name) {
  if (Status s = CheckName(name); !s) return s;
  std::error_code ec;
  if (!fs::remove(Path(name), ec)) {
    if (ec) return MakeError(ErrorCode::kIo, "cannot remove " + Path(name) + ": " + ec.message());
    return MakeError(ErrorCode::kNotFound, "no saved diagram '" + name + "'");
  }
  return SyncDirectory(directory_);
}

}  // namespace mogra
