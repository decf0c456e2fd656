#include "synth/cost_matrix.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>

#include "core/file_io.h"
#include "db/exr_memory_stream.h"
#include "synth/png.h"

namespace mogra {
namespace {

constexpr size_t kMaxClips = 16384;

// A compact perceptual ramp (viridis, 5 stops), t in [0, 1].
void Colour(float t, unsigned char* rgb) {
  static constexpr float kStops[5][3] = {{0.267f, 0.005f, 0.329f},
                                         {0.231f, 0.322f, 0.546f},
                                         {0.128f, 0.567f, 0.551f},
                                         {0.369f, 0.789f, 0.383f},
                                         {0.993f, 0.906f, 0.144f}};
  t = std::clamp(t, 0.0f, 1.0f) * 4.0f;
  const int i = std::min(3, static_cast<int>(t));
  const float f = t - float(i);
  for (int c = 0; c < 3; ++c) {
    const float v = kStops[i][c] + (kStops[i + 1][c] - kStops[i][c]) * f;
    rgb[c] = static_cast<unsigned char>(std::lround(v * 255.0f));
  }
}

}  // namespace

Result<CostMatrix> ComputeCostMatrix(const TransitionIndex& index, int32_t symbol) {
  if (symbol < kAnySymbol || symbol >= int32_t(index.symbols().size())) {
    return MakeError(ErrorCode::kInvalidInput, "symbol out of range");
  }
  const auto [first, last] = symbol < 0 ? std::pair<uint32_t, uint32_t>(0, uint32_t(index.size()))
                                        : index.SymbolRows(uint32_t(symbol));
  const size_t n = last - first;
  if (n > kMaxClips) {
    return MakeError(ErrorCode::kUnsupported,
                     std::to_string(n) + " clips make too large a matrix (at most " +
                         std::to_string(kMaxClips) + "; choose one --symbol)");
  }
  CostMatrix m;
  m.clip_ids.reserve(n);
  for (uint32_t r = first; r < last; ++r) m.clip_ids.push_back(index.clip(r).clip_id);
  m.costs.resize(n * n);
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = 0; j < n; ++j) m.costs[size_t{i} * n + j] = index.Cost(first + i, first + j);
  }
  return m;
}

Status WriteCostMatrixExr(const CostMatrix& matrix, const std::string& path) {
  const int n = static_cast<int>(matrix.size());
  if (n == 0) return MakeError(ErrorCode::kInvalidInput, "an empty matrix has no image");
  std::string ids;
  for (int64_t id : matrix.clip_ids) ids += (ids.empty() ? "" : ",") + std::to_string(id);
  std::string encoded;
  try {
    Imf::Header header(n, n);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    header.insert("mogra.clips", Imf::StringAttribute(ids));
    header.insert("mogra.layout", Imf::StringAttribute("row = from clip (end), column = to clip "
                                                       "(start), value = transition cost"));
    ExrMemoryOStream stream(encoded);
    Imf::OutputFile file(stream, header);
    Imf::FrameBuffer frame_buffer;
    char* base = const_cast<char*>(reinterpret_cast<const char*>(matrix.costs.data()));
    frame_buffer.insert("Y",
                        Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * size_t(n)));
    file.setFrameBuffer(frame_buffer);
    file.writePixels(n);
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kIo,
                     std::string("cannot encode the matrix as OpenEXR: ") + e.what());
  }
  return WriteFileAtomically(path, encoded);
}

Status WriteCostMatrixPng(const CostMatrix& matrix, const std::string& path, float* scale_max) {
  const size_t n = matrix.size();
  if (n == 0) return MakeError(ErrorCode::kInvalidInput, "an empty matrix has no image");
  std::vector<float> sorted(matrix.costs);
  const size_t at = std::min(sorted.size() - 1, sorted.size() * 95 / 100);
  std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(at), sorted.end());
  const float top = sorted[at] > 0.0f ? sorted[at] : 1.0f;
  if (scale_max) *scale_max = top;
  std::vector<unsigned char> rgb(n * n * 3);
  for (size_t i = 0; i < n * n; ++i) Colour(matrix.costs[i] / top, rgb.data() + 3 * i);
  auto encoded = EncodePngRgb8(int(n), int(n), rgb.data());
  MOGRA_TRY(encoded);
  return WriteFileAtomically(path, *encoded);
}

}  // namespace mogra
