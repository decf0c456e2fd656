// A take file (db/take_store.h, either layout) on arbitrary bytes: ReadTakeExrInfo, then, with
// the skeleton its header describes, ReadTakeExrFrames over the first frames and over the last.
// What it accepts must be stable: the values it decodes, encoded again in layout 2, decode to the
// same bits. The bytes go through a file because the reader reads files (it reads only the
// chunks it needs).
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>

#include "db/skeleton_json.h"
#include "db/take_store.h"
#include "fuzz/fuzz_targets.h"

namespace mogra::fuzz {
namespace {

// At most this many frames are decoded per input, so that a header claiming millions of frames
// costs nothing but its own check.
constexpr uint32_t kFramesRead = 600;

const std::string& ScratchPath() {
  static const std::string kPath = "/tmp/mogra-fuzz-take-" + std::to_string(::getpid()) + ".exr";
  return kPath;
}

}  // namespace

int TakeFile(const uint8_t* data, size_t size) {
  const std::string& path = ScratchPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  auto info = ReadTakeExrInfo(path);
  if (!info) return 0;
  auto skeleton = SkeletonFromJson(info->header.skeleton_json);
  if (!skeleton || info->frames == 0) return 0;
  const uint32_t end = std::min(info->frames, kFramesRead);
  std::vector<float> values;
  if (!ReadTakeExrFrames(path, *skeleton, 0, end, values).ok()) return 0;
  if (info->frames > kFramesRead) {
    std::vector<float> tail;
    (void)ReadTakeExrFrames(path, *skeleton, info->frames - 1, info->frames, tail);
  }
  const Motion motion(end, skeleton->channel_count(), 0.01, values);
  auto encoded = EncodeTakeExr(*skeleton, motion, info->header);
  Check(encoded.ok(), "decoded channels encode again");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(encoded->data(), static_cast<std::streamsize>(encoded->size()));
  }
  std::vector<float> again;
  Check(ReadTakeExrFrames(path, *skeleton, 0, end, again).ok(), "re-encoded take reads back");
  Check(again.size() == values.size() &&
            std::memcmp(again.data(), values.data(), values.size() * sizeof(float)) == 0,
        "re-encoded take is bit-exact");
  return 0;
}

}  // namespace mogra::fuzz
