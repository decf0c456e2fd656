#include "synth/transition_cost.h"

#include <cmath>
#include <string>

namespace mogra {
namespace {

Error Invalid(std::string message) {
  return MakeError(ErrorCode::kInvalidInput, std::move(message));
}

bool ValidWeights(const TransitionWeights& w) {
  for (float x : {w.pose, w.joint_velocity, w.root_velocity, w.turning}) {
    if (!(x >= 0.0f) || !std::isfinite(x)) return false;
  }
  return true;
}

constexpr BoundaryBlock kBlocks[kBoundaryBlockCount] = {
    BoundaryBlock::kPose, BoundaryBlock::kJointVelocity, BoundaryBlock::kRootVelocity,
    BoundaryBlock::kTurning};

}  // namespace

float TransitionWeights::Of(BoundaryBlock block) const {
  switch (block) {
    case BoundaryBlock::kPose:
      return pose;
    case BoundaryBlock::kJointVelocity:
      return joint_velocity;
    case BoundaryBlock::kRootVelocity:
      return root_velocity;
    case BoundaryBlock::kTurning:
      return turning;
  }
  return 0.0f;
}

Result<TransitionNormaliser> TransitionNormaliser::Fit(std::span<const float> rows,
                                                       const TransitionWeights& weights) {
  constexpr uint32_t kDim = kBoundaryDimension;
  if (rows.empty()) return Invalid("no boundary features to normalise");
  if (rows.size() % kDim != 0) {
    return Invalid("boundary features hold " + std::to_string(rows.size()) +
                   " values, not a multiple of " + std::to_string(kDim));
  }
  if (!ValidWeights(weights)) return Invalid("transition weights must be finite and >= 0");
  const size_t n = rows.size() / kDim;
  std::array<double, kDim> sum{}, sum2{};
  for (size_t r = 0; r < n; ++r) {
    for (uint32_t d = 0; d < kDim; ++d) {
      const float x = rows[r * kDim + d];
      if (!std::isfinite(x)) return Invalid("a boundary feature is not finite");
      sum[d] += x;
    }
  }
  for (size_t r = 0; r < n; ++r) {
    for (uint32_t d = 0; d < kDim; ++d) {
      const double x = rows[r * kDim + d] - sum[d] / double(n);
      sum2[d] += x * x;
    }
  }
  TransitionNormaliser out;
  out.weights_ = weights;
  for (BoundaryBlock block : kBlocks) {
    const BoundaryBlockInfo info = BoundaryBlockOf(block);
    const double block_scale = weights.Of(block) / std::sqrt(double(info.size));
    for (uint32_t d = info.offset; d < info.offset + info.size; ++d) {
      const double sd = std::sqrt(sum2[d] / double(n));
      out.scales_[d] = sd > 1e-9 ? static_cast<float>(block_scale / sd) : 0.0f;
    }
  }
  return out;
}

Result<TransitionNormaliser> TransitionNormaliser::FromScales(std::span<const float> scales,
                                                              const TransitionWeights& weights) {
  if (scales.size() != kBoundaryDimension) {
    return Invalid("expected " + std::to_string(kBoundaryDimension) + " scales, found " +
                   std::to_string(scales.size()));
  }
  if (!ValidWeights(weights)) return Invalid("transition weights must be finite and >= 0");
  TransitionNormaliser out;
  out.weights_ = weights;
  for (uint32_t d = 0; d < kBoundaryDimension; ++d) {
    if (!std::isfinite(scales[d]) || scales[d] < 0.0f) return Invalid("a scale is not finite");
    out.scales_[d] = scales[d];
  }
  return out;
}

void TransitionNormaliser::Apply(std::span<const float> raw, std::span<float> out) const {
  for (uint32_t d = 0; d < kBoundaryDimension; ++d) out[d] = raw[d] * scales_[d];
}

void TransitionNormaliser::ApplyRows(std::span<float> rows) const {
  for (size_t r = 0; r + kBoundaryDimension <= rows.size(); r += kBoundaryDimension) {
    for (uint32_t d = 0; d < kBoundaryDimension; ++d) rows[r + d] *= scales_[d];
  }
}

}  // namespace mogra
