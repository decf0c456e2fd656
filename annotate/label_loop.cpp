#include "annotate/label_loop.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace mogra {
namespace {

Error Invalid(std::string message) {
  return MakeError(ErrorCode::kInvalidInput, std::move(message));
}

// Eight partial sums in one vector (GCC/Clang vector extensions: two SSE registers on any
// x86-64), so no single sum is reassociated; every distance of the loop (incremental or full)
// goes through here, so they agree to the bit. Every 32 dimensions the partial total is compared
// with `bound`: partial sums of squares only grow (rounding is monotonic), so once it exceeds the
// bound the full distance would too, and the scan stops early (returns a value > bound). Most
// clips are far from most others, which is what makes a confirm at 10,000 clips cheap.
using Lanes = float __attribute__((vector_size(32)));

// By reference: a 32-byte vector passed by value has an ABI that depends on -mavx (-Wpsabi).
float Total(const Lanes& acc) {
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

float SquaredDistance(const float* a, const float* b, uint32_t dim,
                      float bound = std::numeric_limits<float>::infinity()) {
  Lanes acc = {};
  uint32_t d = 0;
  for (; d + 8 <= dim; d += 8) {
    Lanes x, y;
    std::memcpy(&x, a + d, sizeof x);
    std::memcpy(&y, b + d, sizeof y);
    const Lanes diff = x - y;
    acc += diff * diff;
    if ((d & 31) == 24 && Total(acc) > bound) return Total(acc);
  }
  for (uint32_t j = 0; d < dim; ++d, ++j) {
    const float x = a[d] - b[d];
    acc[j] += x * x;
  }
  return Total(acc);
}

bool Before(float d2a, size_t a, float d2b, size_t b) {
  return d2a < d2b || (d2a == d2b && a < b);
}

}  // namespace

Result<LabelLoop> LabelLoop::Build(std::span<const float> features,
                                   const KnnFeatureOptions& feature_options,
                                   const LabelLoopOptions& options) {
  if (options.k == 0) return Invalid("k must be at least 1");
  LabelLoop loop;
  loop.dim_ = KnnFeatureDimension(feature_options);
  loop.options_ = options;
  if (features.size() % loop.dim_ != 0) {
    return Invalid("feature values (" + std::to_string(features.size()) +
                   ") are not a multiple of the dimension " + std::to_string(loop.dim_));
  }
  for (float x : features) {
    if (!std::isfinite(x)) return Invalid("a clip feature is not finite");
  }
  const std::vector<FeatureBlock> blocks = KnnFeatureBlocks(feature_options);
  loop.scale_.Fit(features, loop.dim_, blocks);
  double weights2 = 0.0;
  for (const FeatureBlock& block : blocks) weights2 += double(block.weight) * block.weight;
  loop.prior_weight_ =
      1.0f / (static_cast<float>(std::sqrt(2.0 * weights2)) + options.distance_epsilon);
  const size_t rows = features.size() / loop.dim_;
  loop.data_.resize(features.size());
  for (size_t r = 0; r < rows; ++r) {
    loop.scale_.Apply(features.data() + r * loop.dim_, loop.data_.data() + r * loop.dim_);
  }
  loop.state_.assign(rows, RowState::kProposedRow);
  loop.label_.assign(rows, 0);
  loop.confirmed_position_.assign(rows, 0);
  loop.neighbour_.assign(rows * options.k, 0);
  loop.neighbour_d2_.assign(rows * options.k, 0.0f);
  loop.neighbour_count_.assign(rows, 0);
  loop.prediction_.assign(rows, {});
  return loop;
}

Result<size_t> LabelLoop::AddRow(std::span<const float> feature) {
  if (feature.size() != dim_) {
    return Invalid("feature has " + std::to_string(feature.size()) + " values, the loop " +
                   std::to_string(dim_));
  }
  for (float x : feature) {
    if (!std::isfinite(x)) return Invalid("a clip feature is not finite");
  }
  const size_t row = state_.size();
  data_.resize(data_.size() + dim_);
  scale_.Apply(feature.data(), data_.data() + row * dim_);
  state_.push_back(RowState::kProposedRow);
  label_.push_back(0);
  confirmed_position_.push_back(0);
  neighbour_.resize(neighbour_.size() + options_.k, 0);
  neighbour_d2_.resize(neighbour_d2_.size() + options_.k, 0.0f);
  neighbour_count_.push_back(0);
  prediction_.emplace_back();
  Scan(row);
  Revote(row);
  return row;
}

uint32_t LabelLoop::LabelOf(std::string_view symbol) {
  auto [it, added] =
      label_index_.try_emplace(std::string(symbol), static_cast<uint32_t>(vocabulary_.size()));
  if (added) {
    vocabulary_.emplace_back(symbol);
    label_count_.push_back(0);
  }
  return it->second;
}

size_t LabelLoop::ConfirmedWith(std::string_view symbol) const {
  auto it = label_index_.find(std::string(symbol));
  return it == label_index_.end() ? 0 : label_count_[it->second];
}

std::string_view LabelLoop::symbol(size_t row) const {
  if (row >= state_.size() || state_[row] != RowState::kConfirmedRow) return {};
  return vocabulary_[label_[row]];
}

float LabelLoop::Distance2(size_t a, size_t b, float bound) const {
  return SquaredDistance(&data_[a * dim_], &data_[b * dim_], dim_, bound);
}

float LabelLoop::Bound(size_t q) const {
  const uint32_t count = neighbour_count_[q];
  if (count < options_.k) return std::numeric_limits<float>::infinity();
  return neighbour_d2_[q * options_.k + count - 1];
}

bool LabelLoop::Enters(size_t q, float d2, size_t row) const {
  const uint32_t count = neighbour_count_[q];
  if (count < options_.k) return true;
  const size_t last = q * options_.k + count - 1;
  return Before(d2, row, neighbour_d2_[last], neighbour_[last]);
}

void LabelLoop::Insert(size_t q, float d2, size_t row) {
  const size_t base = q * options_.k;
  uint32_t count = neighbour_count_[q];
  if (count < options_.k) ++count;
  // Shift the worse ones down (the last falls off when full).
  size_t i = base + count - 1;
  while (i > base && Before(d2, row, neighbour_d2_[i - 1], neighbour_[i - 1])) {
    neighbour_[i] = neighbour_[i - 1];
    neighbour_d2_[i] = neighbour_d2_[i - 1];
    --i;
  }
  neighbour_[i] = static_cast<uint32_t>(row);
  neighbour_d2_[i] = d2;
  neighbour_count_[q] = count;
}

void LabelLoop::Scan(size_t q) {
  neighbour_count_[q] = 0;
  for (size_t c : confirmed_) {
    const float d2 = Distance2(q, c, Bound(q));
    if (Enters(q, d2, c)) Insert(q, d2, c);
  }
}

bool LabelLoop::Revote(size_t q) {
  Prediction next;
  const uint32_t count = neighbour_count_[q];
  if (state_[q] == RowState::kProposedRow && count > 0) {
    const size_t base = q * options_.k;
    vote_labels_.resize(count);
    for (uint32_t i = 0; i < count; ++i) vote_labels_[i] = label_[neighbour_[base + i]];
    votes_.resize(vocabulary_.size(), 0.0f);
    const KnnVote vote = VoteNeighbours(vote_labels_, std::span(&neighbour_d2_[base], count),
                                        options_.distance_epsilon, votes_, vote_order_);
    next = {true, vote.label, vote.confidence, vote.nearest_distance};
  }
  if (next == prediction_[q]) return false;
  prediction_[q] = next;
  return true;
}

bool LabelLoop::HasNeighbour(size_t q, size_t row) const {
  const size_t base = q * options_.k;
  for (uint32_t i = 0; i < neighbour_count_[q]; ++i) {
    if (neighbour_[base + i] == row) return true;
  }
  return false;
}

Status LabelLoop::Confirm(size_t row, std::string_view symbol, std::vector<size_t>& changed) {
  if (symbol.empty()) return Invalid("a confirmed clip needs a symbol");
  if (row >= state_.size() || state_[row] == RowState::kRemovedRow) return Status::Ok();
  const uint32_t label = LabelOf(symbol);
  if (state_[row] == RowState::kConfirmedRow) {
    if (label_[row] == label) return Status::Ok();
    --label_count_[label_[row]];
    ++label_count_[label];
    label_[row] = label;  // a correction: the same neighbours, another vote
    for (size_t q = 0; q < state_.size(); ++q) {
      if (state_[q] == RowState::kProposedRow && HasNeighbour(q, row) && Revote(q))
        changed.push_back(q);
    }
    return Status::Ok();
  }
  state_[row] = RowState::kConfirmedRow;
  label_[row] = label;
  ++label_count_[label];
  neighbour_count_[row] = 0;
  prediction_[row] = {};
  confirmed_position_[row] = confirmed_.size();
  confirmed_.push_back(row);
  for (size_t q = 0; q < state_.size(); ++q) {
    if (state_[q] != RowState::kProposedRow) continue;
    const float d2 = Distance2(q, row, Bound(q));
    if (!Enters(q, d2, row)) continue;
    Insert(q, d2, row);
    if (Revote(q)) changed.push_back(q);
  }
  return Status::Ok();
}

void LabelLoop::Unconfirm(size_t row, std::vector<size_t>& changed) {
  if (row >= state_.size() || state_[row] != RowState::kConfirmedRow) return;
  const size_t position = confirmed_position_[row];
  confirmed_[position] = confirmed_.back();
  confirmed_position_[confirmed_[position]] = position;
  confirmed_.pop_back();
  --label_count_[label_[row]];
  state_[row] = RowState::kProposedRow;
  for (size_t q = 0; q < state_.size(); ++q) {
    if (q == row || state_[q] != RowState::kProposedRow || !HasNeighbour(q, row)) continue;
    Scan(q);
    if (Revote(q)) changed.push_back(q);
  }
  Scan(row);
  Revote(row);
}

void LabelLoop::Remove(size_t row, std::vector<size_t>& changed) {
  if (row >= state_.size() || state_[row] == RowState::kRemovedRow) return;
  Unconfirm(row, changed);
  state_[row] = RowState::kRemovedRow;
  neighbour_count_[row] = 0;
  prediction_[row] = {};
}

void LabelLoop::Recompute() {
  for (size_t q = 0; q < state_.size(); ++q) {
    if (state_[q] != RowState::kProposedRow) continue;
    Scan(q);
    Revote(q);
  }
}

std::vector<LabelLoop::QueueEntry> LabelLoop::Queue(QueueOrder order, size_t limit) const {
  std::vector<QueueEntry> entries;
  for (size_t q = 0; q < state_.size(); ++q) {
    if (state_[q] != RowState::kProposedRow) continue;
    const Prediction& p = prediction_[q];
    entries.push_back({q, p.known ? 1.0f - p.confidence : 1.0f});
  }
  const auto by_doubt = [](const QueueEntry& a, const QueueEntry& b) {
    return a.gain > b.gain || (a.gain == b.gain && a.row < b.row);
  };
  std::sort(entries.begin(), entries.end(), by_doubt);
  if (order == QueueOrder::kExpectedGain && !entries.empty()) {
    size_t pool = std::min(entries.size(), std::max<size_t>(options_.gain_pool, 1));
    // When more rows tie at the pool's last doubt (a cold start: every row is equally unknown),
    // the pool takes an even spread of the tied rows instead of the first ones (one take's).
    const float cut = entries[pool - 1].gain;
    size_t tied_first = 0, tied_end = 0;
    while (tied_first < pool && entries[tied_first].gain > cut) ++tied_first;
    tied_end = tied_first;
    while (tied_end < entries.size() && entries[tied_end].gain == cut) ++tied_end;
    if (tied_end - tied_first > pool - tied_first) {
      const size_t slots = pool - tied_first, tied = tied_end - tied_first;
      for (size_t i = 0; i < slots; ++i)
        std::swap(entries[tied_first + i], entries[tied_first + i * tied / slots]);
      pool = tied_first + slots;
    }
    // Each proposed row's current vote weight W_q.
    std::vector<float> weight(state_.size(), 0.0f);
    for (const QueueEntry& e : entries) {
      const size_t base = e.row * options_.k;
      for (uint32_t i = 0; i < neighbour_count_[e.row]; ++i) {
        weight[e.row] +=
            1.0f / (std::sqrt(std::max(neighbour_d2_[base + i], 0.0f)) + options_.distance_epsilon);
      }
    }
    std::vector<float> doubt(state_.size(), 0.0f);
    for (const QueueEntry& e : entries) doubt[e.row] = e.gain;
    for (size_t i = 0; i < pool; ++i) {
      const size_t p = entries[i].row;
      float gain = doubt[p];
      for (const QueueEntry& e : entries) {
        const size_t q = e.row;
        if (q == p) continue;
        const float d2 = Distance2(q, p, Bound(q));
        if (!Enters(q, d2, p)) continue;
        const float w = 1.0f / (std::sqrt(std::max(d2, 0.0f)) + options_.distance_epsilon);
        gain += doubt[q] * w / (w + weight[q] + prior_weight_);
      }
      entries[i].gain = gain;
    }
    std::sort(entries.begin(), entries.begin() + static_cast<std::ptrdiff_t>(pool), by_doubt);
  }
  if (entries.size() > limit) entries.resize(limit);
  return entries;
}

}  // namespace mogra
