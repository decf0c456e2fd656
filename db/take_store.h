// Take store: one OpenEXR file per take, in one of two layouts (mogra.layout in the header).
//
// Layout 1, frame scanlines (every take imported before layout 2; still read): one FLOAT
// channel per BVH channel, named "Joint.Xrotation" (EXR tools show joints as layers), one
// scanline per frame (the image is 1 pixel wide), ZIP compression (16 scanlines per block).
// No mogra.layout attribute.
//
// Layout 2, channel chunks (what imports write): a deep scanline image one pixel wide, one
// scanline per chunk of kChunkFrames frames, no EXR compression; the pixel's UINT samples of
// channel "mogra.chunk" hold a u32 byte count and the chunk's bytes (db/take_chunk_codec.h:
// each channel over the chunk's frames, predicted and deflated). Extra attributes:
// mogra.layout (int, 2), mogra.frames (int), mogra.chunkFrames (int), mogra.channelCount (int)
// and mogra.channelsHash (int: FNV-1a of the column names in skeleton order, '\n'-separated; the
// names themselves are the skeleton's, in mogra.skeleton) and, for a lossy take only,
// mogra.precision (double, metres: the FK error bound it was stored under).
//
// Both: mogra.frameTime (double, s), mogra.sourceSha256 (string), mogra.skeleton (JSON string,
// metres), mogra.unitScale (double, metres per file unit). Values are exactly the take's
// Motion (positions in metres, rotations in BVH degrees), bit for bit, unless lossy.
//
// Reading frames [first, end) reads and decodes only the chunks (or ZIP blocks) covering them.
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

enum class TakeLayout : int { kFrameScanlines = 1, kChannelChunks = 2 };
// What imports and `mogra migrate` write.
inline constexpr TakeLayout kCurrentTakeLayout = TakeLayout::kChannelChunks;
// Frames per chunk of layout 2: a 1,000-frame read decodes at most 5 chunks; 128 or 512 change
// the corpus size by under 1% (docs/benchmarks.md).
inline constexpr uint32_t kChunkFrames = 256;

struct TakeFileInfo {
  TakeFileHeader header;
  TakeLayout layout = TakeLayout::kFrameScanlines;
  uint32_t frames = 0;
  uint32_t chunk_frames = 0;  // layout 2; 16 (one ZIP block) for layout 1
  double precision = 0.0;     // metres; 0 = lossless (bit-exact)
  // Layout 1: the file's channels in its (sorted) order; layout 2: the column names of the
  // skeleton in mogra.skeleton (empty if it does not parse).
  std::vector<std::string> channel_names;
  uint32_t channel_count = 0;  // layout 2: mogra.channelCount
  int32_t channels_hash = 0;   // layout 2: mogra.channelsHash
};

struct TakeEncoding {
  TakeLayout layout = kCurrentTakeLayout;
  // libdeflate's level: 0 stores, 1 is fastest, 12 smallest; outside 0-12 is an error. The
  // default is the knee measured on the sample corpus (docs/benchmarks.md, mogra_bench_import):
  // level 2 stores within 0.7% of level 6's bytes (0.156x against 0.155x the BVH text) for 21%
  // less encode CPU; level 1 is 1.8% larger again.
  int level = 2;
  // Lossy (layout 2 only): one quantization step per column (degrees for rotations, metres for
  // positions; 0 keeps that column exact), and the FK error bound they were chosen for
  // (db/take_precision.h), recorded as mogra.precision. Empty: lossless.
  std::vector<double> steps;
  double precision = 0.0;
};

// Encodes the whole motion as an EXR file in memory (callers decide where and how it is written).
Result<std::string> EncodeTakeExr(const Skeleton& skeleton, const Motion& motion,
                                  const TakeFileHeader& header, const TakeEncoding& encoding = {});

// Reads the header and channel list only.
Result<TakeFileInfo> ReadTakeExrInfo(const std::string& path);

// Reads frames [first, end) into `out` (frames × skeleton.channel_count(), skeleton column
// order), from either layout. Only the chunks covering the range are read and decoded. The one
// function every reader of channels goes through (Library::LoadTake, check, migrate).
// `content_key`: when not empty, what identifies the take's decoded values, whatever file holds
// them (the catalog's data_sha256). Layout 2 chunks decoded under a key are kept in a small
// per-thread cache, so consecutive clips of one take inflate their shared chunk once. Readers
// that must see the file itself (check, migrate) pass none.
Status ReadTakeExrFrames(const std::string& path, const Skeleton& skeleton, uint32_t first,
                         uint32_t end, std::vector<float>& out, std::string_view content_key = {});
// Empties the calling thread's cache of decoded chunks and frees it: benchmarks that time the
// store's reads call it before each one, so they measure the file and not the cache.
void ForgetDecodedChunks();

}  // namespace mogra
