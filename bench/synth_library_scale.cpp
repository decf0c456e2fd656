#include "bench/synth_library_scale.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mogra::bench {

Result<SynthesisResources> ScaleResources(const SynthesisResources& base, uint32_t copies,
                                          uint32_t seed) {
  SynthesisResources out;
  out.catalog_revision = base.catalog_revision;
  out.library = base.library;
  const size_t clips = base.library.clips.size();
  for (uint32_t c = 1; c < copies; ++c) {
    for (size_t i = 0; i < clips; ++i) {
      LibraryClip copy = base.library.clips[i];
      copy.clip_id += int64_t{c} * kCopyStride;
      copy.index_row = -1;  // found by clip id in the new index
      if (copy.trimmed_from >= 0) copy.trimmed_from += static_cast<int32_t>(c * clips);
      if (copy.symbol < out.library.clips_of_symbol.size()) {
        out.library.clips_of_symbol[copy.symbol].push_back(
            static_cast<uint32_t>(out.library.clips.size()));
      }
      out.library.clips.push_back(std::move(copy));
    }
  }
  for (LibraryClip& clip : out.library.clips) clip.index_row = -1;

  const BoundarySet& raw = base.index.boundaries();
  constexpr uint32_t kDim = kBoundaryDimension;
  const size_t rows = raw.clips.size();
  std::vector<double> spread(kDim, 0.0);
  for (const std::vector<float>* m : {&raw.starts, &raw.ends}) {
    for (uint32_t d = 0; d < kDim; ++d) {
      double sum = 0, squares = 0;
      for (size_t r = 0; r < rows; ++r) sum += (*m)[(r * kDim) + d];
      const double mean = rows ? sum / double(rows) : 0.0;
      for (size_t r = 0; r < rows; ++r) {
        const double x = (*m)[(r * kDim) + d] - mean;
        squares += x * x;
      }
      spread[d] = std::max(spread[d], rows ? std::sqrt(squares / double(rows)) : 0.0);
    }
  }
  BoundarySet set;
  set.feature_options = raw.feature_options;
  set.symbols = raw.symbols;
  set.catalog_revision = raw.catalog_revision;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  for (uint32_t c = 0; c < copies; ++c) {
    for (size_t r = 0; r < rows; ++r) {
      BoundaryClip clip = raw.clips[r];
      clip.clip_id += int64_t{c} * kCopyStride;
      set.clips.push_back(clip);
      for (uint32_t d = 0; d < kDim; ++d) {
        const float jitter = c == 0 ? 0.0f : 0.05f * static_cast<float>(spread[d]);
        set.starts.push_back(raw.starts[(r * kDim) + d] + (jitter * noise(rng)));
        set.ends.push_back(raw.ends[(r * kDim) + d] + (jitter * noise(rng)));
      }
    }
  }
  auto index = TransitionIndex::Build(std::move(set), base.index.options());
  if (!index) return index.error();
  out.index = std::move(*index);
  auto tracks = ComputeClipTracks(out.library);
  if (!tracks) return tracks.error();
  out.tracks = std::move(*tracks);
  return out;
}

}  // namespace mogra::bench
