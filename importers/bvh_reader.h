// BVH reader: text → RawBvh (the editable, file-unit form).
//
// Accepts the full grammar: HIERARCHY, one or more ROOTs, JOINT, End Site, OFFSET,
// CHANNELS with 0–6 channels in any order, MOTION, Frames:, Frame Time:. Any whitespace (tabs,
// CRLF, lone CR, trailing blanks), a UTF-8 byte-order mark, and numbers such as ".0083333",
// "-0", "+1" and "1e-05". Keywords are matched case-insensitively ("End site").
//
// Every failure is an Error whose message starts with "name:line:column: " and says what was
// expected and what was found. The reader never recurses, so hierarchy depth is bounded only by
// memory, and it allocates nothing per value: the motion is parsed straight into one array.
//
// Several ROOTs (several performers in one file) come back as several skeletons, each with the
// range of frame columns it owns.
//
// Strict by default. BvhReadOptions::lenient (`mogra import --lenient`) accepts the near misses
// that real exporters write, each with a warning in RawBvh::warnings:
//   - a frame count that disagrees with "Frames:": whole frame lines after the declared count are
//     imported too; fewer lines than declared are imported as they are (at least one);
//   - trailing text after the last frame (lines that are not whole frames, with no frame line
//     after them), including a last line cut off without a final newline: ignored.
// Anything else stays an error: a bad value in the middle of the frames is not trailing text.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "core/skeleton.h"

namespace mogra {

// An accepted deviation (lenient mode): `message` starts with "name:line:column: ".
struct BvhWarning {
  uint32_t line = 0;
  std::string message;
};

struct BvhReadOptions {
  bool lenient = false;
};

struct RawBvh {
  std::vector<RawSkeleton> skeletons;  // one per ROOT, in file order
  std::vector<uint32_t> first_column;  // first frame column of each skeleton
  uint32_t channel_count = 0;          // values per frame line (all skeletons)
  uint32_t frame_count = 0;
  double frame_time = 0.0;           // seconds
  std::vector<float> values;         // frame_count × channel_count, file units and degrees
  std::vector<BvhWarning> warnings;  // lenient mode: what was accepted
};

// `name` is used only in messages ("walk.bvh:12:5: …").
Result<RawBvh> ParseBvh(std::string_view text, std::string_view name,
                        const BvhReadOptions& options = {});

// Reads the file in one buffer and parses it.
Result<RawBvh> ReadBvhFile(const std::string& path, const BvhReadOptions& options = {});

}  // namespace mogra
