// Take store: one OpenEXR scanline image per take.
//
// Layout: one FLOAT channel per BVH channel, named "Joint.Xrotation" (so EXR tools show joints as
// layers), one scanline per frame (the image is 1 pixel wide), ZIP compression (16 scanlines
// per block, so a frame range decompresses only the blocks it touches). Header attributes:
// mogra.frameTime (double, s), mogra.sourceSha256 (string), mogra.skeleton (JSON string,
// metres), mogra.unitScale (double, metres per file unit).
//
// Values are exactly the take's Motion: positions in metres, rotations in BVH degrees.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/motion.h"
#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

struct TakeFileHeader {
  double frame_time = 0.0;
  double unit_scale = 1.0;
  std::string source_sha256;
  std::string skeleton_json;
};

struct TakeFileInfo {
  TakeFileHeader header;
  uint32_t frames = 0;
  std::vector<std::string> channel_names;  // in the file's (sorted) order
};

// Encodes the whole motion as an EXR file in memory (callers decide where and how it is written).
// `zip_level` is libdeflate's: 0 stores, 1 is fastest, 12 smallest; outside 0-12 is an error.
Result<std::string> EncodeTakeExr(const Skeleton& skeleton, const Motion& motion,
                                  const TakeFileHeader& header, int zip_level = 1);

// Reads the header and channel list only.
Result<TakeFileInfo> ReadTakeExrInfo(const std::string& path);

// Reads frames [first, end) into `out` (frames × skeleton.channel_count(), skeleton column
// order). Only the scanline blocks covering the range are decompressed.
Status ReadTakeExrFrames(const std::string& path, const Skeleton& skeleton, uint32_t first,
                         uint32_t end, std::vector<float>& out);

}  // namespace mogra
