// Channel chunk codec: a run of frames of a take, compressed channel by channel (layout 2 of the
// take store, db/take_store.h).
//
// Why: within one frame, a take's channels are poorly correlated with each other, but each
// channel is smooth over time. So a chunk stores each channel's run of frames on its own, as the
// residuals of a per-channel predictor, and deflates the residuals byte plane by byte plane (the
// high bytes of small residuals are zero and vanish). On the sample corpus this is 0.17× the BVH
// text against 0.44× for one scanline per frame with ZIP (docs/benchmarks.md).
//
// Per channel, the encoder picks the cheapest of (estimated by the residuals' bit lengths):
//   constant        every frame has the same bits (offset channels, unused translations);
//   bits, order 1/2 the float's bit pattern as an integer, predicted by the previous value (1) or
//                   by linear extrapolation of the two previous ones (2);
//   decimal d, 1/2  every value is exactly what parsing a number with d decimals gives:
//                   value == (float)((double)(float)(k / 10^d) * scale) for an integer k, with
//                   `scale` the channel's ChannelCoding::scale (metres per file unit for a
//                   position, 1 for a rotation); k is predicted as above. BVH text has a fixed
//                   number of decimals (CMU 4, MocapBank 2), so k moves in small steps where
//                   the float's low bits are noise;
//   quantized, 1/2  only when ChannelCoding::step > 0 (the lossy mode): k = round(value / step),
//                   decoded as (float)(k * step), so the error is at most step / 2 (plus the
//                   float rounding). Not bit-exact, by request.
// Every lossless mode is checked value by value when chosen: decoding gives back the input bits.
//
// Chunk bytes (all deflated as one raw DEFLATE stream, libdeflate):
//   per channel, in column order: u8 mode, then its parameters (u8 d, or f64 step; little-endian)
//   and the first value (u32 bits, or i32 k); then the residuals (zigzag u32) of every
//   non-constant channel after its first frame, channel after channel, as four byte planes
//   (all low bytes first).
//
// Buffers are the caller's; a ChunkCoder keeps its scratch, so a take's chunks allocate nothing
// after the first. One ChunkCoder per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/result.h"

struct libdeflate_compressor;
struct libdeflate_decompressor;

namespace mogra {

// How one column is coded. `scale`: what the file's number was multiplied by to give the stored
// value (metres per file unit for positions, 1 for rotations); only a hint for the decimal
// predictor, which is verified anyway. `step` > 0: quantize to multiples of it (lossy).
struct ChannelCoding {
  double scale = 1.0;
  double step = 0.0;
};

// Largest chunk a decoder accepts (frames × columns), so that a corrupt header cannot ask for
// unbounded memory.
inline constexpr size_t kMaxChunkValues = size_t{1} << 26;

class ChunkCoder {
 public:
  // `level`: libdeflate's, 0-12 (outside: valid() is false).
  explicit ChunkCoder(int level = 2);
  ~ChunkCoder();
  ChunkCoder(const ChunkCoder&) = delete;
  ChunkCoder& operator=(const ChunkCoder&) = delete;
  bool valid() const { return compressor_ != nullptr; }

  // Encodes frames [0, frames) of `values` (row-major, `stride` floats per frame, `columns` of
  // them used) into `out` (replaced). `coding` has `columns` entries.
  Status Encode(const float* values, size_t stride, size_t columns, uint32_t frames,
                const ChannelCoding* coding, std::string& out);

  // Decodes a chunk of exactly `frames` × `columns` into `values` (row-major, `stride` floats
  // per frame). `coding[c].scale` must be what the encoder was given. Corrupt input is an
  // error (kCorrupt), never a crash; `values` may then be partly written.
  // `prefix` in [1, frames]: only frames [0, prefix) are reconstructed and written (`values`
  // holds prefix rows); 0 means all. The whole stream is still inflated and checked, but a read
  // that ends early in a chunk skips the predictor's work on the frames after it.
  Status Decode(const char* data, size_t size, size_t columns, uint32_t frames,
                const ChannelCoding* coding, float* values, size_t stride, uint32_t prefix = 0);

 private:
  struct Deleters {
    void operator()(libdeflate_compressor* c) const;
    void operator()(libdeflate_decompressor* d) const;
  };
  std::unique_ptr<libdeflate_compressor, Deleters> compressor_;
  std::unique_ptr<libdeflate_decompressor, Deleters> decompressor_;
  std::vector<uint8_t> raw_;         // the chunk before deflate / after inflate
  std::vector<uint32_t> residuals_;  // every channel's residuals, channel after channel
  std::vector<uint32_t> candidate_;  // one channel's residuals under the mode being tried
  std::vector<int64_t> integers_;    // one channel's k (decimal or quantized)
};

}  // namespace mogra
