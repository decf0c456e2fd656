#include "db/take_chunk_codec.h"

#include <libdeflate.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace mogra {
namespace {

enum Mode : uint8_t {
  kConstant = 0,
  kBits1 = 1,
  kBits2 = 2,
  kDecimal1 = 3,
  kDecimal2 = 4,
  kQuantized1 = 5,
  kQuantized2 = 6,
};
constexpr uint8_t kModeCount = 7;

constexpr int kMaxDecimals = 9;
constexpr double kPowersOfTen[kMaxDecimals + 1] = {1e0, 1e1, 1e2, 1e3, 1e4,
                                                   1e5, 1e6, 1e7, 1e8, 1e9};
constexpr int64_t kIntegerLimit = int64_t{1} << 31;  // |k| and integer residuals stay below it
// Largest header of one column: mode, a double, a 32-bit first value.
constexpr size_t kMaxColumnHeader = 1 + 8 + 4;

uint32_t BitsOf(float value) {
  return std::bit_cast<uint32_t>(value);
}
float FloatOf(uint32_t bits) {
  return std::bit_cast<float>(bits);
}
uint32_t ZigZag(int32_t r) {
  return (static_cast<uint32_t>(r) << 1) ^ static_cast<uint32_t>(r >> 31);
}
int32_t UnZigZag(uint32_t z) {
  return static_cast<int32_t>((z >> 1) ^ (0u - (z & 1u)));
}
uint32_t BitLength(uint32_t z) {
  return static_cast<uint32_t>(std::bit_width(z));
}

// std::llround (half away from zero) for |x| < 2^31, inline: libm's is a call per value, and
// the decimal search makes two per float. Truncation and the subtraction are exact here.
int64_t RoundHalfAway(double x) {
  int64_t r = static_cast<int64_t>(x);
  const double fraction = x - static_cast<double>(r);
  if (fraction >= 0.5) ++r;
  if (fraction <= -0.5) --r;
  return r;
}

float DecimalValue(int64_t k, int decimals, double scale) {
  return static_cast<float>(
      static_cast<double>(static_cast<float>(static_cast<double>(k) / kPowersOfTen[decimals])) *
      scale);
}
float QuantizedValue(int64_t k, double step) {
  return static_cast<float>(static_cast<double>(k) * step);
}

bool IsOrderTwo(uint8_t mode) {
  return mode == kBits2 || mode == kDecimal2 || mode == kQuantized2;
}

// The float bit patterns, predicted modulo 2^32 (always invertible, so always available).
uint32_t BitsPrediction(const uint32_t* x, uint32_t i, bool order_two) {
  return order_two && i >= 2 ? 2u * x[i - 1] - x[i - 2] : x[i - 1];
}
// The residuals' bit lengths under both orders, in one pass: [0] order one, [1] order two.
struct Costs {
  uint64_t order[2] = {0, 0};
};
Costs BitsCosts(const uint32_t* x, uint32_t n) {
  Costs costs;
  for (uint32_t i = 1; i < n; ++i) {
    costs.order[0] += BitLength(ZigZag(static_cast<int32_t>(x[i] - BitsPrediction(x, i, false))));
    costs.order[1] += BitLength(ZigZag(static_cast<int32_t>(x[i] - BitsPrediction(x, i, true))));
  }
  return costs;
}

int64_t IntegerPrediction(const int64_t* k, uint32_t i, bool order_two) {
  return order_two && i >= 2 ? 2 * k[i - 1] - k[i - 2] : k[i - 1];
}
// Both orders' costs in one pass; an order whose residual does not fit 32 bits is not available
// (`fits[order]` false, its cost meaningless).
Costs IntegerCosts(const int64_t* k, uint32_t n, bool (&fits)[2]) {
  Costs costs;
  fits[0] = fits[1] = true;
  for (uint32_t i = 1; i < n; ++i) {
    for (int order = 0; order < 2; ++order) {
      const int64_t r = k[i] - IntegerPrediction(k, i, order == 1);
      if (r <= -kIntegerLimit || r >= kIntegerLimit) {
        fits[order] = false;
        continue;
      }
      costs.order[order] += BitLength(ZigZag(static_cast<int32_t>(r)));
    }
  }
  return costs;
}

// The decimals d such that every value is DecimalValue(k, d, scale) for an integer k (which go to
// `k`), or -1. One pass: d only grows, and when it does the k found so far are recomputed at the
// new d (a value exact at fewer decimals is exact at more, but its k must be recomputed and
// checked: the rounding of value / scale can land on a neighbour).
int FindDecimals(const uint32_t* bits, uint32_t n, double scale, int64_t* k) {
  if (!(scale > 0.0) || !std::isfinite(scale)) return -1;
  int decimals = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const double value = FloatOf(bits[i]);
    if (!std::isfinite(value)) return -1;
    for (const int before = decimals;; ++decimals) {
      if (decimals > kMaxDecimals) return -1;
      const double scaled = value / scale * kPowersOfTen[decimals];
      if (std::fabs(scaled) >= static_cast<double>(kIntegerLimit)) return -1;
      const int64_t candidate = RoundHalfAway(scaled);
      if (BitsOf(DecimalValue(candidate, decimals, scale)) != bits[i]) continue;
      k[i] = candidate;
      if (decimals == before) break;
      for (uint32_t j = 0; j < i; ++j) {
        const double earlier =
            static_cast<double>(FloatOf(bits[j])) / scale * kPowersOfTen[decimals];
        k[j] = RoundHalfAway(earlier);
        if (BitsOf(DecimalValue(k[j], decimals, scale)) != bits[j]) return -1;
      }
      break;
    }
  }
  return decimals;
}

bool Quantize(const uint32_t* bits, uint32_t n, double step, int64_t* k) {
  for (uint32_t i = 0; i < n; ++i) {
    const double scaled = static_cast<double>(FloatOf(bits[i])) / step;
    if (!std::isfinite(scaled) || std::fabs(scaled) >= static_cast<double>(kIntegerLimit)) {
      return false;
    }
    k[i] = std::llround(scaled);
  }
  return true;
}

template <typename T>
void Append(std::vector<uint8_t>& out, T value) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

template <typename T>
T Load(const uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

Error Corrupt(const std::string& what) {
  return MakeError(ErrorCode::kCorrupt, "corrupt channel chunk: " + what);
}

}  // namespace

void ChunkCoder::Deleters::operator()(libdeflate_compressor* c) const {
  libdeflate_free_compressor(c);
}
void ChunkCoder::Deleters::operator()(libdeflate_decompressor* d) const {
  libdeflate_free_decompressor(d);
}

ChunkCoder::ChunkCoder(int level)
    : compressor_(level >= 0 && level <= 12 ? libdeflate_alloc_compressor(level) : nullptr),
      decompressor_(libdeflate_alloc_decompressor()) {}

ChunkCoder::~ChunkCoder() = default;

Status ChunkCoder::Encode(const float* values, size_t stride, size_t columns, uint32_t frames,
                          const ChannelCoding* coding, std::string& out) {
  if (!valid()) return MakeError(ErrorCode::kInvalidInput, "deflate level is outside 0-12");
  if (frames == 0 || columns == 0 || size_t{frames} * columns > kMaxChunkValues) {
    return MakeError(ErrorCode::kInternal, "channel chunk size out of range");
  }
  raw_.clear();
  residuals_.clear();
  candidate_.resize(frames);
  integers_.resize(frames);
  uint32_t* x = candidate_.data();
  int64_t* k = integers_.data();
  for (size_t c = 0; c < columns; ++c) {
    for (uint32_t i = 0; i < frames; ++i) x[i] = BitsOf(values[i * stride + c]);
    bool constant = true;
    for (uint32_t i = 1; i < frames && constant; ++i) constant = x[i] == x[0];
    if (constant) {
      raw_.push_back(kConstant);
      Append(raw_, x[0]);
      continue;
    }
    // Integer modes (quantized, or decimal) are tried first; the bit-pattern modes always work.
    uint8_t mode = kBits1;
    const Costs bits = BitsCosts(x, frames);
    uint64_t best = bits.order[0];
    if (bits.order[1] < best) {
      best = bits.order[1];
      mode = kBits2;
    }
    int decimals = -1;
    const double step = coding[c].step;
    const bool quantized = step > 0.0 && std::isfinite(step) && Quantize(x, frames, step, k);
    if (!quantized) decimals = FindDecimals(x, frames, coding[c].scale, k);
    if (quantized || decimals >= 0) {
      const uint8_t first_mode = quantized ? kQuantized1 : kDecimal1;
      bool fits[2];
      const Costs integers = IntegerCosts(k, frames, fits);
      // Quantized: always chosen (the caller asked for it), order 1 or 2 whichever is cheaper.
      if (fits[0] && (quantized || integers.order[0] < best)) {
        best = integers.order[0];
        mode = first_mode;
      }
      if (fits[1] && (integers.order[1] < best || (quantized && mode != first_mode))) {
        mode = first_mode + 1;
      }
    }
    raw_.push_back(mode);
    const bool order_two = IsOrderTwo(mode);
    if (mode == kBits1 || mode == kBits2) {
      Append(raw_, x[0]);
      for (uint32_t i = 1; i < frames; ++i) {
        residuals_.push_back(ZigZag(static_cast<int32_t>(x[i] - BitsPrediction(x, i, order_two))));
      }
      continue;
    }
    if (mode == kDecimal1 || mode == kDecimal2) {
      raw_.push_back(static_cast<uint8_t>(decimals));
    } else {
      Append(raw_, step);
    }
    Append(raw_, static_cast<int32_t>(k[0]));
    for (uint32_t i = 1; i < frames; ++i) {
      residuals_.push_back(ZigZag(static_cast<int32_t>(k[i] - IntegerPrediction(k, i, order_two))));
    }
  }
  const size_t header = raw_.size();
  const size_t count = residuals_.size();
  raw_.resize(header + 4 * count);
  for (int plane = 0; plane < 4; ++plane) {
    uint8_t* dst = raw_.data() + header + plane * count;
    for (size_t i = 0; i < count; ++i) dst[i] = static_cast<uint8_t>(residuals_[i] >> (8 * plane));
  }
  out.resize(libdeflate_deflate_compress_bound(compressor_.get(), raw_.size()));
  const size_t size = libdeflate_deflate_compress(compressor_.get(), raw_.data(), raw_.size(),
                                                  out.data(), out.size());
  if (size == 0) return MakeError(ErrorCode::kInternal, "deflate failed");
  out.resize(size);
  return Status::Ok();
}

Status ChunkCoder::Decode(const char* data, size_t size, size_t columns, uint32_t frames,
                          const ChannelCoding* coding, float* values, size_t stride,
                          uint32_t prefix) {
  if (frames == 0 || columns == 0 || size_t{frames} * columns > kMaxChunkValues) {
    return Corrupt("size out of range");
  }
  if (prefix == 0 || prefix > frames) prefix = frames;
  raw_.resize(columns * kMaxColumnHeader + 4 * columns * size_t{frames});
  size_t inflated = 0;
  if (libdeflate_deflate_decompress(decompressor_.get(), data, size, raw_.data(), raw_.size(),
                                    &inflated) != LIBDEFLATE_SUCCESS) {
    return Corrupt("bad deflate stream");
  }
  // First pass: the headers, so that the residual planes' size is known.
  const uint8_t* p = raw_.data();
  const uint8_t* const end = raw_.data() + inflated;
  size_t moving = 0;
  for (size_t c = 0; c < columns; ++c) {
    if (p >= end || *p >= kModeCount) return Corrupt("bad mode");
    const uint8_t mode = *p++;
    const size_t parameters = mode == kConstant || mode == kBits1 || mode == kBits2 ? 4
                              : mode == kDecimal1 || mode == kDecimal2              ? 5
                                                                                    : 12;
    if (static_cast<size_t>(end - p) < parameters) return Corrupt("truncated header");
    p += parameters;
    if (mode != kConstant) ++moving;
  }
  const size_t count = moving * (frames - 1);
  if (static_cast<size_t>(end - p) != 4 * count) return Corrupt("residual size mismatch");
  const uint8_t* planes = p;
  size_t next = 0;          // index of the next residual
  size_t column_start = 0;  // index of the current column's first residual
  auto residual = [&](size_t i) {
    return static_cast<uint32_t>(planes[i]) | static_cast<uint32_t>(planes[count + i]) << 8 |
           static_cast<uint32_t>(planes[2 * count + i]) << 16 |
           static_cast<uint32_t>(planes[3 * count + i]) << 24;
  };
  p = raw_.data();
  for (size_t c = 0; c < columns; ++c) {
    const uint8_t mode = *p++;
    float* column = values + c;
    if (mode == kConstant) {
      const float value = FloatOf(Load<uint32_t>(p));
      p += 4;
      for (uint32_t i = 0; i < prefix; ++i) column[i * stride] = value;
      continue;
    }
    // Each moving column owns frames - 1 residuals; a prefix stops early, so start from there.
    next = column_start;
    column_start += frames - 1;
    const bool order_two = IsOrderTwo(mode);
    if (mode == kBits1 || mode == kBits2) {
      uint32_t previous = Load<uint32_t>(p), before = previous;
      p += 4;
      column[0] = FloatOf(previous);
      for (uint32_t i = 1; i < prefix; ++i) {
        const uint32_t prediction = order_two && i >= 2 ? 2u * previous - before : previous;
        const uint32_t current = prediction + static_cast<uint32_t>(UnZigZag(residual(next++)));
        column[i * stride] = FloatOf(current);
        before = previous;
        previous = current;
      }
      continue;
    }
    const bool decimal = mode == kDecimal1 || mode == kDecimal2;
    int decimals = 0;
    double step = 0.0;
    if (decimal) {
      decimals = *p++;
      if (decimals > kMaxDecimals) return Corrupt("bad decimal count");
    } else {
      step = Load<double>(p);
      p += 8;
      if (!(step > 0.0) || !std::isfinite(step)) return Corrupt("bad quantization step");
    }
    const double scale = coding[c].scale;
    int64_t previous = Load<int32_t>(p), before = previous;
    p += 4;
    auto value_of = [&](int64_t k) {
      return decimal ? DecimalValue(k, decimals, scale) : QuantizedValue(k, step);
    };
    column[0] = value_of(previous);
    for (uint32_t i = 1; i < prefix; ++i) {
      const int64_t prediction = order_two && i >= 2 ? 2 * previous - before : previous;
      const int64_t current = prediction + UnZigZag(residual(next++));
      if (current <= -kIntegerLimit || current >= kIntegerLimit) return Corrupt("value overflow");
      column[i * stride] = value_of(current);
      before = previous;
      previous = current;
    }
  }
  return Status::Ok();
}

}  // namespace mogra
