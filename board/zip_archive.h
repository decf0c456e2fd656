// A ZIP archive of named files, built in memory with libzip (Debian libzip-dev): the board's
// download of every player's BVH in one file.
#pragma once

#include <ctime>
#include <span>
#include <string>
#include <string_view>

#include "core/result.h"

namespace mogra {

struct ZipEntry {
  std::string name;        // path inside the archive (UTF-8, '/' separated)
  std::string_view bytes;  // must outlive the ZipArchive call
};

// The archive's bytes, every entry deflated, each stamped with `modified`. kInvalidInput for an
// empty or duplicate name; kInternal when libzip fails.
Result<std::string> ZipArchive(std::span<const ZipEntry> entries, std::time_t modified);

}  // namespace mogra
