// Whole-file reads and crash-safe writes.
//
// WriteFileAtomically writes to a temporary file in the destination's directory, fsyncs it,
// renames it over the destination and fsyncs the directory: a reader (or a crash) sees either the
// old file or the complete new one, never a partial write.
#pragma once

#include <string>
#include <string_view>

#include "core/result.h"

namespace mogra {

// Reads the whole file into one buffer.
Result<std::string> ReadWholeFile(const std::string& path);

Status WriteFileAtomically(const std::string& path, std::string_view contents);

// fsync of a directory, so that a rename inside it is durable.
Status SyncDirectory(const std::string& directory);

// syncfs(2) of the filesystem holding `path`: one wait for many freshly written files, where an
// fsync per file would wait for each in turn.
Status SyncFilesystem(const std::string& path);

// A directory of outputs that appears whole or not at all. Files are written into a hidden
// staging directory beside the target (`<parent>/.<name>.partial-<pid>-<random>`); Publish()
// fsyncs it and renames it onto the target in one step, exchanging it with an existing target
// (renameat2 RENAME_EXCHANGE) and then removing the old contents. A crash before Publish leaves
// only the hidden staging directory, which the next StagedDirectory for the same target removes
// once its process is gone; a crash after it leaves the complete new directory. The destructor
// removes an unpublished staging directory (an error path).
class StagedDirectory {
 public:
  // Creates the target's parent directories and the staging directory.
  static Result<StagedDirectory> Create(const std::string& target);
  StagedDirectory(StagedDirectory&& other) noexcept;
  StagedDirectory& operator=(StagedDirectory&&) = delete;
  StagedDirectory(const StagedDirectory&) = delete;
  ~StagedDirectory();

  const std::string& path() const { return staging_; }  // write the outputs here
  const std::string& target() const { return target_; }
  Status Publish();

 private:
  StagedDirectory(std::string target, std::string staging)
      : target_(std::move(target)), staging_(std::move(staging)) {}
  std::string target_, staging_;
  bool published_ = false;
};

// "strerror(errno)" with the path, for error messages.
std::string SystemErrorMessage(std::string_view what, const std::string& path);

}  // namespace mogra
