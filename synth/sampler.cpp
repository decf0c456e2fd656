#include "synth/sampler.h"

#include "synth/action_alignment.h"
#include "synth/sampler_moves.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mogra {
namespace {

constexpr double kErrorFloor = 0.05;  // every clip and node keeps a chance to be picked

}  // namespace

using sampler_moves::Accept;
using sampler_moves::LeafCount;
using sampler_moves::Slack;
using sampler_moves::Uniform01;
using sampler_moves::UniformIndex;

Chain::Chain(const SynthesisProblem& problem, const Grammar& grammar, const ClipLibrary& library,
             const ClipTracks& tracks, const TransitionIndex* index,
             const SynthesisWeights& weights, const SamplerOptions& options, uint64_t seed,
             double temperature)
    : grammar_(grammar),
      library_(library),
      index_(index),
      options_(options),
      evaluator_(problem, grammar, library, tracks, index, weights),
      deriver_(grammar, options.max_actions),
      rng_(seed),
      temperature_(temperature) {
  index_symbol_.assign(grammar.terminal_count(), -1);
  for (SymbolId t = 0; t < grammar.terminal_count() && index; ++t) {
    if (auto id = index->SymbolId(grammar.symbol_name(t)))
      index_symbol_[t] = static_cast<int32_t>(*id);
  }
  transitions_.resize(options.candidates);
  row_clip_begin_.assign(index ? index->size() + 1 : 1, 0);
  for (uint32_t clip = 0; clip < library.clips.size(); ++clip) {
    const int32_t row = evaluator_.Row(clip);
    if (row >= 0 && size_t(row) + 1 < row_clip_begin_.size()) ++row_clip_begin_[size_t(row) + 1];
  }
  for (size_t r = 1; r < row_clip_begin_.size(); ++r) row_clip_begin_[r] += row_clip_begin_[r - 1];
  row_clips_.resize(row_clip_begin_.back());
  std::vector<uint32_t> filled(row_clip_begin_.begin(), row_clip_begin_.end() - 1);
  for (uint32_t clip = 0; clip < library.clips.size(); ++clip) {
    const int32_t row = evaluator_.Row(clip);
    if (row >= 0 && size_t(row) + 1 < row_clip_begin_.size())
      row_clips_[filled[size_t(row)]++] = clip;
  }
  mean_frames_.assign(grammar.terminal_count(), 0.0);
  for (SymbolId t = 0; t < grammar.terminal_count(); ++t) {
    const std::vector<uint32_t>& pool = library.clips_of_symbol[t];
    for (uint32_t clip : pool) mean_frames_[t] += library.clips[clip].frames;
    if (!pool.empty()) mean_frames_[t] /= static_cast<double>(pool.size());
  }
}

void Chain::Reset(const Scene& scene) {
  scene_ = scene;
  evaluator_.InstantiateAll(scene_);
  energy_ = evaluator_.Evaluate(scene_, &errors_).total();
}

double Chain::PickWeight(double error) const {
  return error + kErrorFloor;
}

// The index's candidates for action a of character c: the k best clips of the same terminal to
// follow the previous clip and the k best to precede the next one, as library clip indices.
// They depend only on the neighbours, not on the clip being replaced, so the forward and the
// reverse Q_I move see the same set N.
void Chain::CandidatesFor(uint32_t c, uint32_t a, std::vector<uint32_t>& out) {
  out.clear();
  const CharacterState& s = scene_.characters[c];
  const int32_t symbol = index_symbol_[s.actions[a]];
  if (!index_ || symbol < 0) return;
  QueryOptions query;
  query.confirmed_only = true;
  auto collect = [&](bool next, uint32_t neighbour) {
    const int32_t row = evaluator_.Row(neighbour);
    if (row < 0) return;
    auto n =
        next ? index_->NextOfRow(static_cast<uint32_t>(row), symbol, transitions_, scratch_, query)
             : index_->PrevOfRow(static_cast<uint32_t>(row), symbol, transitions_, scratch_, query);
    if (!n.ok()) return;
    // The pool's clips of each candidate row, in pool order (both ascending by library index).
    for (size_t i = 0; i < n.value(); ++i) {
      const uint32_t candidate = transitions_[i].row;
      for (uint32_t k = row_clip_begin_[candidate]; k < row_clip_begin_[candidate + 1]; ++k) {
        const uint32_t clip = row_clips_[k];
        if (library_.clips[clip].symbol == s.actions[a] &&
            std::find(out.begin(), out.end(), clip) == out.end()) {
          out.push_back(clip);
        }
      }
    }
  };
  if (a > 0) collect(true, s.clips[a - 1]);
  if (a + 1 < s.clips.size()) collect(false, s.clips[a + 1]);
}

// Q_I. Forward: pick (c, a) with p = w(e_ca) / W, then y' with
//   q(y' | y) = α·[y' ∈ N] / |N| + (1 − α) / |S|        (α = 0 when N is empty),
// S the terminal's clips, N the index candidates (independent of y). The reverse move picks the
// same (c, a) in the new state with p' = w(e'_ca) / W' and proposes y with q(y | y') by the same
// formula. Hastings: log r = −(E' − E)/T + log p' − log p + log q(y | y') − log q(y' | y).
//
// A player's last action mixes in a third way (g_tail: every player acts until the scene's
// end): with probability γ = tail_mix its clip is drawn by length, weights
// t(y') = exp(−|L* − len(y')| / τ) over S, L* = len(y) + E_o − F_c the length that ends the
// player when the others' latest end E_o comes (F_c: its frames), τ = timed_frames:
//   q(y' | y) = γ·t(y')/Σ_S t + (1 − γ)·(α·[y' ∈ N]/|N| + (1 − α)/|S|).
// The move changes neither E_o nor F_c − len(y), so the reverse move has the same L*.
bool Chain::ClipStep() {
  double total = 0.0;
  for (const auto& row : errors_) {
    for (double e : row) total += PickWeight(e);
  }
  if (total <= 0.0) return false;
  double pick = Uniform01(rng_) * total;
  uint32_t c = 0, a = 0;
  bool found = false;
  for (c = 0; c < errors_.size() && !found; ++c) {
    for (a = 0; a < errors_[c].size(); ++a) {
      pick -= PickWeight(errors_[c][a]);
      if (pick <= 0.0) {
        found = true;
        break;
      }
    }
    if (found) break;
  }
  if (!found) {  // rounding: the last clip
    for (c = static_cast<uint32_t>(errors_.size()); c-- > 0;) {
      if (!errors_[c].empty()) break;
    }
    a = static_cast<uint32_t>(errors_[c].size()) - 1;
  }
  CharacterState& s = scene_.characters[c];
  const std::vector<uint32_t>& pool = library_.clips_of_symbol[s.actions[a]];
  ++stats_.clip.proposed;
  if (pool.size() < 2) return false;
  CandidatesFor(c, a, candidates_);
  const double alpha = candidates_.empty() ? 0.0 : options_.neighbour_mix;
  const uint32_t old_clip = s.clips[a];
  // The length-targeted draw for the last action (see above).
  const bool last = a + 1 == s.clips.size();
  const double gamma = last && s.clips.size() > 0 ? options_.tail_mix : 0.0;
  double length_total = 0.0;
  if (gamma > 0.0) {
    const double target = static_cast<double>(library_.clips[old_clip].frames) +
                          evaluator_.OthersEnd(c) - static_cast<double>(s.total_frames);
    const double tau = std::max(1e-3f, options_.timed_frames);
    timed_weights_.resize(pool.size());
    for (size_t k = 0; k < pool.size(); ++k) {
      timed_weights_[k] = std::exp(-std::abs(target - library_.clips[pool[k]].frames) / tau);
      length_total += timed_weights_[k];
    }
  }
  uint32_t new_clip = 0;
  if (gamma > 0.0 && length_total > 0.0 && Uniform01(rng_) < gamma) {
    double u = Uniform01(rng_) * length_total;
    size_t k = 0;
    for (; k + 1 < pool.size(); ++k) {
      u -= timed_weights_[k];
      if (u <= 0.0) break;
    }
    new_clip = pool[k];
  } else {
    new_clip = Uniform01(rng_) < alpha ? candidates_[UniformIndex(rng_, candidates_.size())]
                                       : pool[UniformIndex(rng_, pool.size())];
  }
  auto q = [&](uint32_t clip) {
    const bool in_n = std::find(candidates_.begin(), candidates_.end(), clip) != candidates_.end();
    const double drawn = (in_n ? alpha / candidates_.size() : 0.0) + (1.0 - alpha) / pool.size();
    if (gamma <= 0.0 || length_total <= 0.0) return drawn;
    const size_t k = static_cast<size_t>(std::find(pool.begin(), pool.end(), clip) - pool.begin());
    return gamma * timed_weights_[k] / length_total + (1.0 - gamma) * drawn;
  };
  const double log_pick = std::log(PickWeight(errors_[c][a]) / total);
  s.clips[a] = new_clip;
  evaluator_.Instantiate(scene_, c, false);
  const double proposed = evaluator_.EvaluateChanged(scene_, c, &proposal_errors_).total();
  double new_total = 0.0;
  for (const auto& row : proposal_errors_) {
    for (double e : row) new_total += PickWeight(e);
  }
  const double log_reverse_pick = std::log(PickWeight(proposal_errors_[c][a]) / new_total);
  const double log_ratio = -(proposed - energy_) / temperature_ + log_reverse_pick - log_pick +
                           std::log(q(old_clip)) - std::log(q(new_clip));
  if (Accept(log_ratio, rng_)) {
    energy_ = proposed;
    std::swap(errors_, proposal_errors_);
    ++stats_.clip.accepted;
    return true;
  }
  s.clips[a] = old_clip;
  evaluator_.Instantiate(scene_, c, false);
  evaluator_.Rollback();
  return false;
}

void Chain::NodeErrors(const CharacterState& s, const std::vector<double>& clip_errors,
                       std::vector<double>& out) const {
  // log E(node) = Σ log E(child) / (n + 1), leaves: log(clip error + floor). Preorder: children
  // come after their parent, so a reverse sweep sees children first.
  const ParseTree& tree = s.tree;
  out.assign(tree.nodes.size(), 0.0);
  uint32_t leaf = LeafCount(tree);
  for (size_t n = tree.nodes.size(); n-- > 0;) {
    const ParseNode& node = tree.nodes[n];
    if (node.production < 0) {
      --leaf;
      out[n] = std::log(PickWeight(leaf < clip_errors.size() ? clip_errors[leaf] : 0.0));
      continue;
    }
    double sum = 0.0;
    for (uint32_t child : tree.children_of(static_cast<uint32_t>(n))) sum += out[child];
    out[n] = sum / (node.children_size + 1);
  }
}

// Clips for actions [begin, end), drawn in order so that their total length comes near
// `target_frames`. Action i's clip y has probability
//   q_i(y) = γ_i·[y = k_i] + (1 − γ_i)·(β·w(y) / Σ_{y' ∈ S_i} w(y') + (1 − β) / |S_i|),
//   w(y)   = exp(−|target − (before_i + len(y) + rest_i)| / τ),
// k_i = keep[i − begin], the clip to keep (γ_i = keep_mix) or −1 (γ_i = 0); before_i the frames
// of the clips chosen for actions begin..i−1 and rest_i the mean clip lengths of the actions
// after i (β = timed_mix, τ = timed_frames). Returns Σ log q_i of the chosen clips. With `draw`,
// it draws them into clips[begin, end); without, it scores the clips already there (the reverse
// move's probability of re-drawing the old clips).
double Chain::TimedClips(const std::vector<SymbolId>& actions, uint32_t begin, uint32_t end,
                         double target_frames, const std::vector<int32_t>& keep, bool draw,
                         std::vector<uint32_t>& clips) {
  rest_frames_.assign(end - begin + 1, 0.0);
  for (uint32_t i = end; i-- > begin;) {
    rest_frames_[i - begin] = rest_frames_[i - begin + 1] + mean_frames_[actions[i]];
  }
  const double beta = options_.timed_mix, tau = std::max(1e-3f, options_.timed_frames);
  double before = 0.0, log_q = 0.0;
  for (uint32_t i = begin; i < end; ++i) {
    const std::vector<uint32_t>& pool = library_.clips_of_symbol[actions[i]];
    const double rest = rest_frames_[i - begin + 1];
    timed_weights_.resize(pool.size());
    double sum = 0.0;
    for (size_t k = 0; k < pool.size(); ++k) {
      const double miss = target_frames - (before + library_.clips[pool[k]].frames + rest);
      timed_weights_[k] = std::exp(-std::abs(miss) / tau);
      sum += timed_weights_[k];
    }
    const int32_t kept = keep[i - begin];
    const double gamma = kept >= 0 ? options_.keep_mix : 0.0;
    auto q_drawn = [&](size_t k) {
      const double timed = sum > 0.0 ? timed_weights_[k] / sum : 1.0 / pool.size();
      return beta * timed + (1.0 - beta) / static_cast<double>(pool.size());
    };
    auto q = [&](size_t k) {
      return gamma * (static_cast<int64_t>(pool[k]) == kept) + (1.0 - gamma) * q_drawn(k);
    };
    size_t chosen = 0;
    if (draw && gamma > 0.0 && Uniform01(rng_) < gamma) {
      chosen = static_cast<size_t>(
          std::find(pool.begin(), pool.end(), static_cast<uint32_t>(kept)) - pool.begin());
      clips[i] = pool[chosen];
    } else if (draw) {
      double u = Uniform01(rng_);
      for (chosen = 0; chosen + 1 < pool.size(); ++chosen) {
        u -= q_drawn(chosen);
        if (u <= 0.0) break;
      }
      clips[i] = pool[chosen];
    } else {
      chosen = static_cast<size_t>(std::find(pool.begin(), pool.end(), clips[i]) - pool.begin());
    }
    log_q += std::log(q(chosen));
    before += library_.clips[clips[i]].frames;
  }
  return log_q;
}

// Q_S. Forward: pick a nonterminal node v of character c with p = E(v) / Σ E over every
// character's nonterminal nodes; regenerate its subtree with a length in B(L) = [L − s, L + s]
// (probability P_D(new | B(L)), derivation.h) and draw the new actions' clips with TimedClips,
// aiming at D, the old subtree's frames, and keeping the clips of the actions that the alignment
// A(old actions, new actions) pairs (probability Q(new clips | D, old clips)). The reverse move
// picks v in the new tree (regeneration keeps v's preorder index) with p', regenerates the old
// subtree with probability P_D(old | B(L')) — |L − L'| <= s, so L ∈ B(L') — and re-draws the old
// clips aiming at D', the new subtree's frames, keeping the new clips along the same alignment
// (AlignActions is symmetric). Hastings:
//   log r = −(E' − E)/T + log p' + log P_D(old | B(L')) + log Q(old clips | D', new clips)
//                      − log p  − log P_D(new | B(L))  − log Q(new clips | D, old clips).
double Chain::NodeWeights(const Scene& scene, const std::vector<std::vector<double>>& errors,
                          bool changeable_only, std::vector<std::vector<double>>& out) const {
  out.resize(scene.characters.size());
  double total = 0.0;
  for (uint32_t c = 0; c < scene.characters.size(); ++c) {
    NodeErrors(scene.characters[c], errors[c], out[c]);
    const ParseTree& tree = scene.characters[c].tree;
    for (size_t n = 0; n < out[c].size(); ++n) {
      const ParseNode& node = tree.nodes[n];
      const bool eligible = node.production >= 0 &&
                            (!changeable_only || grammar_.productions_of(node.symbol).size() > 1);
      out[c][n] = eligible ? std::exp(out[c][n]) : 0.0;
      total += out[c][n];
    }
  }
  return total;
}

bool Chain::PickNode(bool changeable_only, uint32_t& c, uint32_t& node, double& total) {
  total = NodeWeights(scene_, errors_, changeable_only, node_weights_);
  const std::vector<std::vector<double>>& weights = node_weights_;
  if (total <= 0.0) return false;
  double pick = Uniform01(rng_) * total;
  for (c = 0; c < weights.size(); ++c) {
    for (node = 0; node < weights[c].size(); ++node) {
      pick -= weights[c][node];
      if (pick <= 0.0 && weights[c][node] > 0.0) return true;
    }
  }
  return false;
}

bool Chain::AcceptProposal(double log_ratio, double proposed_energy, MoveStats& stats) {
  if (Accept(log_ratio, rng_)) {
    std::swap(scene_, proposal_);
    std::swap(errors_, proposal_errors_);
    energy_ = proposed_energy;
    ++stats.accepted;
    return true;
  }
  evaluator_.Rollback();  // the evaluator's cache describes the proposal: back to scene_
  return false;
}

bool Chain::SubtreeStep() {
  uint32_t c = 0, node = 0;
  double total = 0.0;
  if (!PickNode(false, c, node, total)) return false;
  ++stats_.subtree.proposed;
  const CharacterState& s = scene_.characters[c];
  const ParseNode& old_node = s.tree.nodes[node];
  const uint32_t length = old_node.end - old_node.begin;
  const uint32_t max_length =
      options_.max_actions - (static_cast<uint32_t>(s.actions.size()) - length);
  const LengthBounds forward = Slack(length, options_.length_slack, max_length);
  double log_new = 0.0;
  proposal_ = scene_;  // copy-assignment reuses the proposal's buffers
  CharacterState& p = proposal_.characters[c];
  if (!deriver_.RegenerateInto(s.tree, node, forward, rng_, derivation_, p.tree, &log_new))
    return false;
  p.tree.Leaves(p.actions);
  const ParseNode& new_node = p.tree.nodes[node];
  const uint32_t new_length = new_node.end - new_node.begin;
  p.clips.assign(p.actions.size(), 0);
  double old_frames = 0.0, new_frames = 0.0;
  for (uint32_t i = 0; i < p.actions.size(); ++i) {
    if (i < new_node.begin) {
      p.clips[i] = s.clips[i];
    } else if (i >= new_node.end) {
      p.clips[i] = s.clips[i - new_length + length];
    } else if (library_.clips_of_symbol[p.actions[i]].empty()) {
      return false;  // a terminal without clips cannot be instantiated
    }
  }
  for (uint32_t i = old_node.begin; i < old_node.end; ++i)
    old_frames += library_.clips[s.clips[i]].frames;
  const std::span<const SymbolId> old_actions(s.actions.data() + old_node.begin, length);
  const std::span<const SymbolId> new_actions(p.actions.data() + new_node.begin, new_length);
  AlignActions(old_actions, new_actions, old_to_new_, new_to_old_, lcs_table_);
  keep_new_.assign(new_length, -1);
  for (uint32_t i = 0; i < new_length; ++i) {
    if (new_to_old_[i] >= 0)
      keep_new_[i] = static_cast<int32_t>(s.clips[old_node.begin + new_to_old_[i]]);
  }
  const double log_inst_new =
      TimedClips(p.actions, new_node.begin, new_node.end, old_frames, keep_new_, true, p.clips);
  for (uint32_t i = new_node.begin; i < new_node.end; ++i)
    new_frames += library_.clips[p.clips[i]].frames;
  keep_old_.assign(length, -1);
  for (uint32_t i = 0; i < length; ++i) {
    if (old_to_new_[i] >= 0)
      keep_old_[i] = static_cast<int32_t>(p.clips[new_node.begin + old_to_new_[i]]);
  }
  std::vector<uint32_t>& old_clips = scene_.characters[c].clips;
  const double log_inst_old =
      TimedClips(s.actions, old_node.begin, old_node.end, new_frames, keep_old_, false, old_clips);
  evaluator_.Instantiate(proposal_, c);
  // Only c changed (and the defenders marking it): the incremental update, undone on rejection.
  const double proposed = evaluator_.EvaluateChanged(proposal_, c, &proposal_errors_).total();
  const double new_total = NodeWeights(proposal_, proposal_errors_, false, proposal_weights_);
  const double new_weight = proposal_weights_[c][node];
  const LengthBounds reverse = Slack(new_length, options_.length_slack, max_length);
  const double log_old = deriver_.LogProbability(s.tree, node, reverse);
  const double log_ratio = -(proposed - energy_) / temperature_ + std::log(new_weight / new_total) +
                           log_old + log_inst_old - std::log(node_weights_[c][node] / total) -
                           log_new - log_inst_new;
  return AcceptProposal(log_ratio, proposed, stats_.subtree);
}

// Q_P, production change. Forward: pick a node v whose symbol has several productions, with
// p = E(v) / Σ E over such nodes, and one of its symbol's other productions uniformly. The old
// and the new right-hand sides are aligned (AlignActions on their symbols): a paired child
// keeps its subtree and its clips, every other new child is derived afresh with a length in
// F = [0, length_slack] (probability P_D(child | F)) and its actions draw clips uniformly. The
// reverse picks v in the new tree with p' and the old production (the same 1 / (n − 1)), the
// alignment pairs the same children, and it re-derives the old unpaired children. Hastings:
//   log r = −(E' − E)/T + log p' + Σ_old unpaired [log P_D(child | F) − Σ log |S_i|]
//                      − log p  − Σ_new unpaired [log P_D(child | F) − Σ log |S_i|].
// An old unpaired child longer than F has P_D = 0: such a move cannot be reversed and is
// rejected. The move inserts or drops a wait before an attack (SA → Moves Attacks) or a feint
// without disturbing the rest of the string, which Q_S does only by re-deriving it all.
bool Chain::ProductionStep() {
  uint32_t c = 0, node = 0;
  double total = 0.0;
  if (!PickNode(true, c, node, total)) return false;
  ++stats_.production.proposed;
  const CharacterState& s = scene_.characters[c];
  const ParseNode& v = s.tree.nodes[node];
  const auto productions = grammar_.productions_of(v.symbol);
  const uint32_t old_index = static_cast<uint32_t>(
      std::find(productions.begin(), productions.end(), static_cast<uint32_t>(v.production)) -
      productions.begin());
  uint32_t new_index = UniformIndex(rng_, productions.size() - 1);
  new_index += new_index >= old_index;
  const uint32_t production = productions[new_index];
  AlignActions(grammar_.rhs(static_cast<uint32_t>(v.production)), grammar_.rhs(production),
               old_to_new_, new_to_old_, lcs_table_);
  const LengthBounds fresh{0, options_.length_slack};
  proposal_ = scene_;  // copy-assignment reuses the proposal's buffers
  CharacterState& p = proposal_.characters[c];
  if (!deriver_.ChangeProductionInto(s.tree, node, production, new_to_old_, fresh, rng_,
                                     derivation_, p.tree)) {
    return false;
  }
  if (LeafCount(p.tree) > options_.max_actions) return false;  // outside the scene space: P = 0
  p.tree.Leaves(p.actions);
  const ParseNode& w = p.tree.nodes[node];
  const uint32_t old_length = v.end - v.begin, new_length = w.end - w.begin;
  p.clips.resize(p.actions.size());
  for (uint32_t i = 0; i < p.actions.size(); ++i) {
    if (i < w.begin) p.clips[i] = s.clips[i];
    if (i >= w.end) p.clips[i] = s.clips[i - new_length + old_length];
  }
  // Kept children copy their clips; fresh ones draw them. `log_fresh` sums the probability of
  // the unpaired children of one side (their derivation and their uniform clips).
  auto log_fresh = [&](const CharacterState& side, uint32_t child) {
    const ParseNode& n = side.tree.nodes[child];
    double log_p = n.production >= 0 ? deriver_.LogProbability(side.tree, child, fresh) : 0.0;
    for (uint32_t i = n.begin; i < n.end; ++i)
      log_p -= std::log(static_cast<double>(library_.clips_of_symbol[side.actions[i]].size()));
    return log_p;
  };
  double log_forward = 0.0, log_reverse = 0.0;
  const auto old_children = s.tree.children_of(node), new_children = p.tree.children_of(node);
  for (uint32_t d = 0; d < new_children.size(); ++d) {
    const ParseNode& n = p.tree.nodes[new_children[d]];
    if (new_to_old_[d] >= 0) {
      const ParseNode& o = s.tree.nodes[old_children[static_cast<size_t>(new_to_old_[d])]];
      std::copy(s.clips.begin() + o.begin, s.clips.begin() + o.end, p.clips.begin() + n.begin);
      continue;
    }
    for (uint32_t i = n.begin; i < n.end; ++i) {
      const std::vector<uint32_t>& pool = library_.clips_of_symbol[p.actions[i]];
      if (pool.empty()) return false;  // a terminal without clips cannot be instantiated
      p.clips[i] = pool[UniformIndex(rng_, pool.size())];
    }
    log_forward += log_fresh(p, new_children[d]);
  }
  for (uint32_t d = 0; d < old_children.size(); ++d) {
    if (old_to_new_[d] < 0) log_reverse += log_fresh(s, old_children[d]);
  }
  if (!std::isfinite(log_reverse)) return false;
  evaluator_.Instantiate(proposal_, c);
  // Only c changed (and the defenders marking it): the incremental update, undone on rejection.
  const double proposed = evaluator_.EvaluateChanged(proposal_, c, &proposal_errors_).total();
  const double new_total = NodeWeights(proposal_, proposal_errors_, true, proposal_weights_);
  const double log_ratio = -(proposed - energy_) / temperature_ +
                           std::log(proposal_weights_[c][node] / new_total) + log_reverse -
                           std::log(node_weights_[c][node] / total) - log_forward;
  return AcceptProposal(log_ratio, proposed, stats_.production);
}

}  // namespace mogra
