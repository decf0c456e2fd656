#include "bench/jittered_boundaries.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mogra::bench {

BoundarySet JitteredBoundaries(const BoundarySet& base, uint32_t copies, uint32_t seed,
                               const std::function<int64_t(uint32_t, const BoundaryClip&)>& id) {
  constexpr uint32_t kDim = kBoundaryDimension;
  const size_t rows = base.clips.size();
  std::vector<double> spread(kDim, 0.0);
  for (const std::vector<float>* m : {&base.starts, &base.ends}) {
    for (uint32_t d = 0; d < kDim; ++d) {
      double sum = 0, squares = 0;
      for (size_t r = 0; r < rows; ++r) sum += (*m)[(r * kDim) + d];
      for (size_t r = 0; r < rows; ++r) {
        const double x = (*m)[(r * kDim) + d] - (sum / double(rows));
        squares += x * x;
      }
      spread[d] = std::max(spread[d], rows ? std::sqrt(squares / double(rows)) : 0.0);
    }
  }
  BoundarySet out;
  out.feature_options = base.feature_options;
  out.symbols = base.symbols;
  out.catalog_revision = base.catalog_revision;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  for (uint32_t c = 0; c < copies; ++c) {
    for (size_t r = 0; r < rows; ++r) {
      BoundaryClip clip = base.clips[r];
      clip.clip_id = id(c, base.clips[r]);
      out.clips.push_back(clip);
      for (uint32_t d = 0; d < kDim; ++d) {
        const float jitter = c == 0 ? 0.0f : 0.05f * static_cast<float>(spread[d]);
        out.starts.push_back(base.starts[(r * kDim) + d] + (jitter * noise(rng)));
        out.ends.push_back(base.ends[(r * kDim) + d] + (jitter * noise(rng)));
      }
    }
  }
  return out;
}

}  // namespace mogra::bench
