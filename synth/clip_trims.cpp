// AddTrimmedVariants (clip_library.h): shorter takes on waiting clips, for timing.
#include <algorithm>
#include <string>

#include "synth/clip_library.h"

namespace mogra {

void AddTrimmedVariants(const ClipLibraryOptions& options, ClipLibrary& library) {
  if (options.trim_step_frames == 0 || options.trim_min_frames == 0) return;
  const size_t full_clips = library.clips.size();
  std::string added;
  for (size_t i = 0; i < full_clips; ++i) {
    const LibraryClip full = library.clips[i];  // a copy: push_back below may reallocate
    const bool trimmable = full.trimmed_from < 0 && full.events.empty() &&
                           std::find(options.trim_symbols.begin(), options.trim_symbols.end(),
                                     full.symbol_name) != options.trim_symbols.end();
    if (!trimmable) continue;
    uint32_t count = 0;
    for (uint32_t frames = options.trim_min_frames; frames < full.frames;
         frames += options.trim_step_frames) {
      LibraryClip variant = full;
      variant.frames = frames;
      variant.trimmed_from = static_cast<int32_t>(i);
      library.clips_of_symbol[full.symbol].push_back(static_cast<uint32_t>(library.clips.size()));
      library.clips.push_back(std::move(variant));
      ++count;
    }
    if (count) {
      added += (added.empty() ? "" : ", ") + full.symbol_name +
               " clip:" + std::to_string(full.clip_id) + " (" + std::to_string(full.frames) +
               " frames) x" + std::to_string(count);
    }
  }
  if (!added.empty()) {
    library.notes.push_back("trimmed variants (every " + std::to_string(options.trim_step_frames) +
                            " frames from " + std::to_string(options.trim_min_frames) +
                            "): " + added);
  }
}

}  // namespace mogra
