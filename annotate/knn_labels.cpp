#include "annotate/knn_labels.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <utility>

#include <flann/flann.hpp>
#include <glm/geometric.hpp>

#include "body/facing.h"
#include "core/fk.h"

namespace mogra {
namespace {

// ---------------------------------------------------------------------------------------------
// Features

constexpr uint32_t kPoseJoints = 5;  // left foot, right foot, left hand, right hand, head

// Global positions of the frames [first, last] of one clip, frame-major.
struct ClipPoses {
  std::span<const glm::vec3> positions;
  uint32_t joints = 0;
  uint32_t frames = 0;  // last - first + 1

  // Joint `j` at fractional frame `s` in [0, frames - 1] (relative to first).
  glm::vec3 At(int32_t j, double s) const {
    const auto i0 = static_cast<uint32_t>(std::floor(s));
    const uint32_t i1 = std::min(i0 + 1, frames - 1);
    const auto t = static_cast<float>(s - i0);
    const auto row = [&](uint32_t i) { return positions[size_t{i} * joints + size_t(j)]; };
    return row(i0) + (row(i1) - row(i0)) * t;
  }
  std::span<const glm::vec3> Frame(uint32_t i) const {
    return positions.subspan(size_t{i} * joints, joints);
  }
};

// Mean facing over the clip's frames; +Z when the hip line gives none.
glm::vec2 MeanFacing(const ClipPoses& poses, const FootJoints& feet) {
  glm::vec2 sum(0.0f);
  for (uint32_t i = 0; i < poses.frames; ++i) sum += FacingDirection(poses.Frame(i), feet);
  const float length = glm::length(sum);
  return length > 1e-6f ? sum / length : glm::vec2(0.0f, 1.0f);
}

// Writes one clip's feature (KnnFeatureDimension values) to `out`.
void WriteFeature(const ClipPoses& poses, const KeyJoints& key, const FootJoints& feet,
                  double frame_time, ClipRange range, const KnnFeatureOptions& options,
                  float* out) {
  const uint32_t n = options.samples;
  const glm::vec2 facing = MeanFacing(poses, feet);
  const double span = poses.frames - 1;  // in frames
  *out++ = static_cast<float>(range.frames() * frame_time);
  for (uint32_t i = 0; i < n; ++i) {
    const double a = span * i / n, b = span * (i + 1) / n;
    glm::vec3 v(0.0f);
    if (b > a) {
      v = (poses.At(key.pelvis, b) - poses.At(key.pelvis, a)) /
          static_cast<float>((b - a) * frame_time);
    }
    const glm::vec3 local = InFacingFrame(v, facing);
    for (int c = 0; c < 3; ++c) *out++ = local[c];
  }
  const int32_t joints[kPoseJoints] = {key.left_foot, key.right_foot, key.left_hand, key.right_hand,
                                       key.head};
  for (uint32_t i = 0; i < n; ++i) {
    const double s = span * i / (n - 1);
    const glm::vec3 pelvis = poses.At(key.pelvis, s);
    for (int32_t j : joints) {
      const glm::vec3 local = InFacingFrame(poses.At(j, s) - pelvis, facing);
      for (int c = 0; c < 3; ++c) *out++ = local[c];
    }
  }
  if (options.reference == DirectionReference::kCaptureZ) {
    *out++ = facing.x;
    *out++ = facing.y;
  }
}

Status CheckRange(ClipRange range, uint32_t frames) {
  if (range.first < range.end && range.end <= frames) return Status::Ok();
  return MakeError(ErrorCode::kInvalidInput,
                   "clip [" + std::to_string(range.first) + ", " + std::to_string(range.end) +
                       ") is empty or outside the take's " + std::to_string(frames) + " frames");
}

// ---------------------------------------------------------------------------------------------
// Propagator helpers

Error Invalid(std::string message) {
  return MakeError(ErrorCode::kInvalidInput, std::move(message));
}

}  // namespace

KnnFeatureOptions GestureKnnFeatureOptions(KnnFeatureOptions options) {
  options.duration_weight = 0.0f;
  options.velocity_weight = 0.0f;
  options.heading_weight = 0.0f;
  options.pose_weight = 1.0f;
  return options;
}

std::vector<FeatureBlock> KnnFeatureBlocks(const KnnFeatureOptions& options) {
  const uint32_t n = options.samples;
  std::vector<FeatureBlock> blocks = {
      {"duration", 0, 1, options.duration_weight},
      {"velocity", 1, 3 * n, options.velocity_weight},
      {"pose", 1 + 3 * n, 3 * kPoseJoints * n, options.pose_weight},
  };
  if (options.reference == DirectionReference::kCaptureZ) {
    blocks.push_back({"heading", 1 + 3 * n + 3 * kPoseJoints * n, 2, options.heading_weight});
  }
  return blocks;
}

uint32_t KnnFeatureDimension(const KnnFeatureOptions& options) {
  const FeatureBlock last = KnnFeatureBlocks(options).back();
  return last.offset + last.size;
}

Result<std::vector<float>> ClipFeatures(const Take& take, const FootJoints& feet,
                                        std::span<const ClipRange> ranges,
                                        const KnnFeatureOptions& options) {
  if (options.samples < 2) return Invalid("KnnFeatureOptions::samples must be at least 2");
  auto key = FindKeyJoints(take.skeleton, feet);
  if (!key) return key.error();
  const uint32_t frames = take.motion.frame_count();
  uint32_t longest = 0;
  for (const ClipRange& range : ranges) {
    MOGRA_TRY(CheckRange(range, frames));
    longest = std::max(longest, range.frames() + 1);
  }
  const uint32_t joints = take.skeleton.joint_count();
  const uint32_t dim = KnnFeatureDimension(options);
  std::vector<glm::vec3> buffer(size_t{longest} * joints);
  std::vector<float> features(ranges.size() * dim);
  for (size_t r = 0; r < ranges.size(); ++r) {
    const ClipRange range = ranges[r];
    // The closing strike (frame `end`) when the take has it: a half cycle's travel ends there.
    const uint32_t last = std::min(range.end, frames - 1);
    ClipPoses poses{std::span(buffer).first(size_t{last - range.first + 1} * joints), joints,
                    last - range.first + 1};
    ComputeGlobalPoses(take.skeleton, take.motion, range.first, last + 1,
                       std::span(buffer).first(poses.positions.size()), {});
    WriteFeature(poses, *key, feet, take.motion.frame_time(), range, options,
                 features.data() + r * dim);
  }
  return features;
}

Result<std::vector<float>> ClipFeature(const Take& take, const FootJoints& feet, ClipRange range,
                                       const KnnFeatureOptions& options) {
  return ClipFeatures(take, feet, std::span(&range, 1), options);
}

// ---------------------------------------------------------------------------------------------
// LabelPropagator

// Mean and standard deviation per dimension over the set, then the block weights. A dimension
// that is constant over the set cannot tell its clips apart, so it gets weight 0.
void FeatureScale::Fit(std::span<const float> features, uint32_t dim,
                       std::span<const FeatureBlock> blocks) {
  const size_t rows = dim ? features.size() / dim : 0;
  std::vector<double> sum(dim, 0.0), sum2(dim, 0.0);
  for (size_t r = 0; r < rows; ++r) {
    for (uint32_t d = 0; d < dim; ++d) sum[d] += features[r * dim + d];
  }
  mean.assign(dim, 0.0f);
  for (uint32_t d = 0; d < dim && rows; ++d)
    mean[d] = static_cast<float>(sum[d] / static_cast<double>(rows));
  for (size_t r = 0; r < rows; ++r) {
    for (uint32_t d = 0; d < dim; ++d) {
      const double x = features[r * dim + d] - mean[d];
      sum2[d] += x * x;
    }
  }
  scale.assign(dim, 0.0f);
  for (const FeatureBlock& block : blocks) {
    const double block_scale = block.weight / std::sqrt(static_cast<double>(block.size));
    for (uint32_t d = block.offset; d < block.offset + block.size && d < dim; ++d) {
      const double sd = rows ? std::sqrt(sum2[d] / static_cast<double>(rows)) : 0.0;
      scale[d] = sd > 1e-9 ? static_cast<float>(block_scale / sd) : 0.0f;
    }
  }
}

KnnVote VoteNeighbours(std::span<const uint32_t> labels, std::span<const float> squared,
                       float distance_epsilon, std::vector<float>& votes,
                       std::vector<uint32_t>& order) {
  order.clear();
  float total = 0.0f;
  for (size_t i = 0; i < labels.size(); ++i) {
    const uint32_t label = labels[i];
    if (label >= votes.size()) votes.resize(label + 1, 0.0f);
    const float weight = 1.0f / (std::sqrt(std::max(squared[i], 0.0f)) + distance_epsilon);
    if (votes[label] == 0.0f) order.push_back(label);
    votes[label] += weight;
    total += weight;
  }
  KnnVote out;
  if (order.empty()) return out;
  uint32_t best = order.front();
  for (uint32_t label : order) {
    if (votes[label] > votes[best]) best = label;
  }
  out.label = best;
  out.confidence = votes[best] / total;
  out.nearest_distance = std::sqrt(std::max(squared[0], 0.0f));
  for (uint32_t label : order) votes[label] = 0.0f;
  return out;
}

struct LabelPropagator::Impl {
  uint32_t dim = 0;
  FeatureScale scale;            // normalised = (x - mean) * scale, fitted on the confirmed set
  std::vector<float> data;       // normalised features, rows × dim (FLANN points into it)
  std::vector<uint32_t> labels;  // per row, an index into vocabulary
  std::vector<std::string> vocabulary;
  std::unique_ptr<flann::Index<flann::L2<float>>> index;
  bool exact = true;
  PropagatorOptions options;

  void Normalise(const float* in, float* out) const { scale.Apply(in, out); }
  Status BuildIndex(size_t rows);
};

// Linear (exact) up to options.max_linear rows, else a randomized KD-tree forest. FLANN reports
// errors as exceptions, which must not leave this module.
Status LabelPropagator::Impl::BuildIndex(size_t rows) {
  exact = rows <= options.max_linear;
  try {
    const flann::Matrix<float> points(data.data(), rows, dim);
    flann::IndexParams params = flann::LinearIndexParams();
    if (!exact) {
      params = flann::KDTreeIndexParams(options.trees);
      flann::seed_random(options.seed);  // FLANN draws its splits from the C rand() state
    }
    index = std::make_unique<flann::Index<flann::L2<float>>>(points, params);
    index->buildIndex();
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, std::string("FLANN index build failed: ") + e.what());
  }
  return Status::Ok();
}

LabelPropagator::LabelPropagator() : impl_(std::make_unique<Impl>()) {}
LabelPropagator::~LabelPropagator() = default;
LabelPropagator::LabelPropagator(LabelPropagator&&) noexcept = default;
LabelPropagator& LabelPropagator::operator=(LabelPropagator&&) noexcept = default;

Status LabelPropagator::Build(std::span<const float> features, std::span<const std::string> symbols,
                              const KnnFeatureOptions& feature_options,
                              const PropagatorOptions& options) {
  const uint32_t dim = KnnFeatureDimension(feature_options);
  if (symbols.empty()) return Invalid("no confirmed clips to propagate labels from");
  if (features.size() != symbols.size() * dim) {
    return Invalid("expected " + std::to_string(symbols.size()) + " features of " +
                   std::to_string(dim) + " values, found " + std::to_string(features.size()) +
                   " values");
  }
  for (float x : features) {
    if (!std::isfinite(x)) return Invalid("a clip feature is not finite");
  }
  auto impl = std::make_unique<Impl>();
  impl->dim = dim;
  impl->options = options;
  for (const std::string& symbol : symbols) {
    if (symbol.empty()) return Invalid("a confirmed clip has an empty symbol");
    auto it = std::find(impl->vocabulary.begin(), impl->vocabulary.end(), symbol);
    impl->labels.push_back(static_cast<uint32_t>(it - impl->vocabulary.begin()));
    if (it == impl->vocabulary.end()) impl->vocabulary.push_back(symbol);
  }
  impl->scale.Fit(features, dim, KnnFeatureBlocks(feature_options));
  impl->data.resize(features.size());
  for (size_t r = 0; r < symbols.size(); ++r) {
    impl->Normalise(features.data() + r * dim, impl->data.data() + r * dim);
  }
  MOGRA_TRY(impl->BuildIndex(symbols.size()));
  impl_ = std::move(impl);
  return Status::Ok();
}

Result<std::vector<LabelPrediction>> LabelPropagator::PredictAll(std::span<const float> features,
                                                                 uint32_t k) const {
  if (!impl_ || !impl_->index)
    return Invalid("the label propagator has no index (call Build first)");
  const Impl& impl = *impl_;
  if (k == 0) return Invalid("k must be at least 1");
  if (features.size() % impl.dim != 0) {
    return Invalid("feature values (" + std::to_string(features.size()) +
                   ") are not a multiple of the dimension " + std::to_string(impl.dim));
  }
  const size_t rows = features.size() / impl.dim;
  const size_t knn = std::min<size_t>(k, impl.labels.size());
  std::vector<LabelPrediction> predictions(rows);
  if (rows == 0) return predictions;
  std::vector<float> queries(features.size());
  for (size_t r = 0; r < rows; ++r) {
    impl.Normalise(features.data() + r * impl.dim, queries.data() + r * impl.dim);
  }
  std::vector<size_t> neighbours(rows * knn);
  std::vector<float> squared(rows * knn);
  try {
    flann::Matrix<size_t> indices(neighbours.data(), rows, knn);
    flann::Matrix<float> dists(squared.data(), rows, knn);
    impl.index->knnSearch(flann::Matrix<float>(queries.data(), rows, impl.dim), indices, dists, knn,
                          flann::SearchParams(impl.options.checks));
  } catch (const std::exception& e) {
    return MakeError(ErrorCode::kInternal, std::string("FLANN search failed: ") + e.what());
  }
  std::vector<float> votes(impl.vocabulary.size(), 0.0f);
  std::vector<uint32_t> order, labels(knn);
  order.reserve(knn);
  for (size_t r = 0; r < rows; ++r) {
    for (size_t i = 0; i < knn; ++i) labels[i] = impl.labels[neighbours[r * knn + i]];
    const KnnVote vote = VoteNeighbours(labels, std::span(&squared[r * knn], knn),
                                        impl.options.distance_epsilon, votes, order);
    predictions[r].symbol = impl.vocabulary[vote.label];
    predictions[r].confidence = vote.confidence;
    predictions[r].nearest_distance = vote.nearest_distance;
  }
  return predictions;
}

Result<LabelPrediction> LabelPropagator::Predict(std::span<const float> feature, uint32_t k) const {
  if (impl_ && impl_->index && feature.size() != impl_->dim) {
    return Invalid("feature has " + std::to_string(feature.size()) + " values, the index " +
                   std::to_string(impl_->dim));
  }
  auto all = PredictAll(feature, k);
  if (!all) return all.error();
  return std::move(all->front());
}

size_t LabelPropagator::size() const {
  return impl_->labels.size();
}
uint32_t LabelPropagator::dimension() const {
  return impl_->dim;
}
bool LabelPropagator::exact() const {
  return impl_->exact;
}

}  // namespace mogra
