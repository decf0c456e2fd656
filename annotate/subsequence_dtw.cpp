#include "annotate/subsequence_dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mogra {
namespace {

constexpr uint32_t kOwnTempo = 2;  // the query is taken at half the target's row rate

float Distance(const float* a, const float* b, uint32_t dimension) {
  float sum = 0.0f;
  for (uint32_t d = 0; d < dimension; ++d) {
    const float x = a[d] - b[d];
    sum += x * x;
  }
  return std::sqrt(sum);
}

}  // namespace

void SubsequenceDtw(std::span<const float> query, std::span<const float> target, uint32_t dimension,
                    const SubsequenceDtwOptions& options, DtwWorkspace& workspace,
                    std::span<float> cost, std::span<uint32_t> start) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  std::fill(cost.begin(), cost.end(), kInfinity);
  std::fill(start.begin(), start.end(), 0u);
  if (dimension == 0) return;
  const size_t m = query.size() / dimension, n = target.size() / dimension;
  if (m == 0 || n == 0 || cost.size() < n || start.size() < n) return;
  const uint32_t max_step = std::max<uint32_t>(1, options.max_step);
  workspace.previous.resize(n);
  workspace.current.resize(n);
  workspace.previous_start.resize(n);
  workspace.current_start.resize(n);
  float* previous = workspace.previous.data();
  float* current = workspace.current.data();
  uint32_t* previous_start = workspace.previous_start.data();
  uint32_t* current_start = workspace.current_start.data();

  // Query row 0 may sit on any target row: the path starts there.
  for (size_t j = 0; j < n; ++j) {
    previous[j] = options.anchored_start && j > 0
                      ? kInfinity
                      : Distance(query.data(), target.data() + j * dimension, dimension);
    previous_start[j] = static_cast<uint32_t>(j);
  }
  for (size_t i = 1; i < m; ++i) {
    const float* q = query.data() + i * dimension;
    // Row i can sit no earlier than target row i (every earlier row advanced at least one).
    for (size_t j = 0; j < std::min(i, n); ++j) current[j] = kInfinity;
    for (size_t j = i; j < n; ++j) {
      float best = kInfinity;
      uint32_t best_start = 0;
      for (uint32_t step = 1; step <= std::min<size_t>(max_step, j); ++step) {
        const float c = previous[j - step];
        if (c == kInfinity) continue;
        const float change =
            static_cast<float>(step > kOwnTempo ? step - kOwnTempo : kOwnTempo - step);
        const float candidate = c + options.step_penalty * change;
        if (candidate < best) {
          best = candidate;
          best_start = previous_start[j - step];
        }
      }
      current[j] = best == kInfinity ? kInfinity
                                     : best + Distance(q, target.data() + j * dimension, dimension);
      current_start[j] = best_start;
    }
    std::swap(previous, current);
    std::swap(previous_start, current_start);
  }
  const auto rows = static_cast<float>(m);
  for (size_t j = 0; j < n; ++j) {
    cost[j] = previous[j] == kInfinity ? kInfinity : previous[j] / rows;
    start[j] = previous_start[j];
  }
}

}  // namespace mogra
