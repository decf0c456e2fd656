#include "bench/synth_library_scale.h"

#include <utility>

#include "bench/jittered_boundaries.h"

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

  BoundarySet set = JitteredBoundaries(base.index.boundaries(), copies, seed,
                                       [](uint32_t copy, const BoundaryClip& clip) {
                                         return clip.clip_id + (int64_t{copy} * kCopyStride);
                                       });
  auto index = TransitionIndex::Build(std::move(set), base.index.options());
  if (!index) return index.error();
  out.index = std::move(*index);
  auto tracks = ComputeClipTracks(out.library);
  if (!tracks) return tracks.error();
  out.tracks = std::move(*tracks);
  return out;
}

}  // namespace mogra::bench
