// Saved tactics-board diagrams: one JSON file each in <db>/diagrams/, beside the catalog, so that
// a database carries its plays. Each save is WriteFileAtomically (temp file, fsync, rename,
// directory fsync): a save that was answered survives a crash or a stop mid-synthesis.
//
// Names are 1–64 characters of letters, digits, space, '_', '-' and '.', not starting with '.'
// (the file is NAME.json): no path ever leaves the directory. Only readable diagrams
// (ParseDiagram) are saved; infeasible ones are (work in progress). Thread-safe: files only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"

namespace mogra {

struct SavedDiagram {
  std::string name;   // the file's name without .json
  std::string title;  // the diagram's "name", when it has one
  uint64_t bytes = 0;
  int64_t modified = 0;  // seconds since the epoch
};

class DiagramStore {
 public:
  explicit DiagramStore(std::string directory);  // created at the first save

  const std::string& directory() const { return directory_; }
  // kInvalidInput naming what is wrong with the name.
  static Status CheckName(const std::string& name);

  Result<std::vector<SavedDiagram>> List() const;           // by name
  Result<std::string> Read(const std::string& name) const;  // kNotFound when absent
  // kInvalidInput for a bad name or a text that is not a diagram (the reader's message).
  Status Save(const std::string& name, const std::string& text);
  Status Remove(const std::string& name);  // kNotFound when absent

 private:
  std::string Path(const std::string& name) const;
  std::string directory_;
};

}  // namespace mogra
