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

// "strerror(errno)" with the path, for error messages.
std::string SystemErrorMessage(std::string_view what, const std::string& path);

}  // namespace mogra
