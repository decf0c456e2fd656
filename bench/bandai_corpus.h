// Bandai Namco dataset 1 as the benchmarks read it (mogra_bench_labels, mogra_bench_examples,
// mogra_bench_effort): file names "dataset-1_{content}_{style}_{id}.bvh", the folder, one take per
// file, and the activity span that stands for a gesture take's ground-truth segment.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "annotate/segment.h"
#include "body/body_joints.h"
#include "core/clip_range.h"
#include "core/result.h"
#include "core/take.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"

namespace mogra::bench {

inline const std::vector<std::string> kBandaiLocomotion = {"walk",       "walk-back", "walk-left",
                                                           "walk-right", "run",       "dash"};

// "dataset-1_walk-back_happy_001" → {"walk-back", "happy"}; empty content for other names.
inline std::pair<std::string, std::string> ContentAndStyle(const std::string& stem) {
  const size_t a = stem.find('_'), b = stem.find('_', a + 1), c = stem.find('_', b + 1);
  if (a == std::string::npos || b == std::string::npos || c == std::string::npos) return {};
  return {stem.substr(a + 1, b - a - 1), stem.substr(b + 1, c - b - 1)};
}

// <samples>/bandai1 when it exists, else `samples` itself.
inline std::filesystem::path BandaiDir(const std::string& samples) {
  const std::filesystem::path root(samples);
  return std::filesystem::is_directory(root / "bandai1") ? root / "bandai1" : root;
}

// The .bvh files of `dir` whose content `keep` accepts, sorted by name.
inline std::vector<std::filesystem::path> BandaiFiles(
    const std::filesystem::path& dir, const std::function<bool(const std::string&)>& keep) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() != ".bvh") continue;
    if (keep(ContentAndStyle(entry.path().stem().string()).first)) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The one take of a BVH file (no database), named by the file's stem.
inline Result<Take> ReadTakeFile(const std::filesystem::path& file) {
  auto raw = ReadBvhFile(file.string());
  if (!raw) return raw.error();
  auto built = BuildTakes(std::move(*raw), file.stem().string());
  if (!built) return built.error();
  if (built->empty()) return MakeError(ErrorCode::kInvalidInput, file.string() + ": no take");
  return std::move(built->front());
}

// A gesture take's ground-truth segment: the first to the last frame where the whole-body speed
// relative to the pelvis (BodySpeed, smoothed over 0.2 s) exceeds rest + 15% of (peak − rest),
// rest its 10th percentile over the take and peak its maximum (the performer stands still before
// and after the gesture). mogra_bench_examples' comment says why this rule.
struct ActivitySpan {
  ClipRange range;
  float rest_speed = 0.0f, peak_speed = 0.0f;
};
inline Result<ActivitySpan> FindActivitySpan(const Take& take, const std::string& name) {
  auto feet = FindFootJoints(take.skeleton);
  if (!feet) return feet.error();
  std::vector<float> speed = BodySpeed(take, *feet);
  const double frame_time = take.motion.frame_time();
  const auto half = static_cast<size_t>(std::lround(0.1 / frame_time));
  std::vector<float> smooth(speed.size());
  for (size_t i = 0; i < speed.size(); ++i) {
    const size_t a = i >= half ? i - half : 0, b = std::min(speed.size(), i + half + 1);
    double sum = 0.0;
    for (size_t k = a; k < b; ++k) sum += speed[k];
    smooth[i] = static_cast<float>(sum / static_cast<double>(b - a));
  }
  if (smooth.empty()) return MakeError(ErrorCode::kInvalidInput, name + ": no frames");
  std::vector<float> sorted = smooth;
  std::sort(sorted.begin(), sorted.end());
  ActivitySpan span;
  span.rest_speed = sorted[sorted.size() / 10];
  span.peak_speed = sorted.back();
  const float threshold = span.rest_speed + 0.15f * (span.peak_speed - span.rest_speed);
  uint32_t first = UINT32_MAX, last = 0;
  for (uint32_t f = 0; f < smooth.size(); ++f) {
    if (smooth[f] > threshold) {
      first = std::min(first, f);
      last = f;
    }
  }
  if (first == UINT32_MAX) return MakeError(ErrorCode::kInvalidInput, name + ": no activity");
  span.range = {first, last + 1};
  return span;
}

}  // namespace mogra::bench
