// Bootstrapping (InitialScene): per character, Metropolis–Hastings over structures alone, with
// uniformly chosen subtree regenerations, on exp(−B(X)), B = g_user/w1 + g_extra + ½·|X|. It
// runs until X contains X̂ and then `bootstrap_polish` iterations more, and keeps the lowest B: a
// short string whose only extra actions are free moves (the main loop adds moves where a path
// needs them). A restart bootstraps again, so the loop reuses its buffers.
#include <algorithm>
#include <cmath>

#include "synth/role_matching.h"
#include "synth/sampler.h"
#include "synth/sampler_moves.h"

namespace mogra {
namespace {

using sampler_moves::Accept;
using sampler_moves::Instantiable;
using sampler_moves::LeafCount;
using sampler_moves::Slack;
using sampler_moves::UniformIndex;

// B(X) of a tree, in buffers reused from call to call.
class BootstrapScore {
 public:
  BootstrapScore(uint32_t c, const CharacterProblem& problem, const Grammar& grammar,
                 const SceneEvaluator& evaluator)
      : c_(c), role_(RoleIds(grammar, problem.role)), evaluator_(evaluator) {}

  double operator()(const ParseTree& tree, uint32_t& lcs) {
    tree.Leaves(leaves_);
    lcs = MatchRole(leaves_, role_, match_, table_);
    matched_.assign(leaves_.size(), 0);
    for (int32_t m : match_) {
      if (m >= 0) matched_[static_cast<size_t>(m)] = 1;
    }
    evaluator_.MarkExtraActions(c_, leaves_, matched_, extra_);
    double extra = 0.0;
    for (uint8_t flag : extra_) extra += evaluator_.ExtraCost(flag);
    const double missing = static_cast<double>(role_.size() - lcs);
    return missing / evaluator_.weights().w_user + extra + 0.5 * leaves_.size();
  }

 private:
  uint32_t c_;
  std::vector<SymbolId> role_, leaves_;
  const SceneEvaluator& evaluator_;
  std::vector<int32_t> match_;
  std::vector<uint16_t> table_;
  std::vector<uint8_t> matched_, extra_;
};

Result<ParseTree> BootstrapTree(uint32_t c, const CharacterProblem& problem, SymbolId start,
                                const Grammar& grammar, const RandomDeriver& deriver,
                                const ClipLibrary& library, const SceneEvaluator& evaluator,
                                const SamplerOptions& options, std::mt19937_64& rng) {
  const uint32_t role = static_cast<uint32_t>(problem.role.size());
  const LengthBounds first{role, std::min(role + 6, options.max_actions)};
  auto derived = deriver.Derive(start, first, rng);
  for (int attempt = 0; attempt < 1000 && derived.ok() && !Instantiable(derived.value(), library);
       ++attempt) {
    derived = deriver.Derive(start, first, rng);
  }
  if (!derived.ok()) return derived.error();
  BootstrapScore score(c, problem, grammar, evaluator);
  ParseTree tree = std::move(derived.value()), next;
  RandomDeriver::Scratch scratch;
  std::vector<uint32_t> inner;
  uint32_t lcs = 0;
  double current = score(tree, lcs);
  ParseTree best_tree = tree;
  double best_score = current;
  uint32_t polish = 0;
  for (uint32_t it = 0; it < options.bootstrap_iterations && polish < options.bootstrap_polish;
       ++it) {
    if (lcs == role) ++polish;
    inner.clear();
    for (uint32_t n = 0; n < tree.nodes.size(); ++n) {
      if (tree.nodes[n].production >= 0) inner.push_back(n);
    }
    const uint32_t node = inner[UniformIndex(rng, inner.size())];
    const uint32_t length = tree.nodes[node].end - tree.nodes[node].begin;
    const uint32_t max_length = options.max_actions - (LeafCount(tree) - length);
    const LengthBounds forward = Slack(length, options.length_slack, max_length);
    double log_new = 0.0;
    if (!deriver.RegenerateInto(tree, node, forward, rng, scratch, next, &log_new) ||
        !Instantiable(next, library)) {
      continue;  // P(X') = 0: rejected
    }
    uint32_t next_lcs = 0;
    const double next_score = score(next, next_lcs);
    uint32_t next_inner = 0;
    for (const ParseNode& n : next.nodes) next_inner += n.production >= 0;
    const ParseNode& v = next.nodes[node];
    const double log_old = deriver.LogProbability(
        tree, node, Slack(v.end - v.begin, options.length_slack, max_length));
    const double log_ratio = -(next_score - current) +
                             std::log(static_cast<double>(inner.size()) / next_inner) + log_old -
                             log_new;
    if (Accept(log_ratio, rng)) {
      std::swap(tree, next);
      lcs = next_lcs;
      current = next_score;
      if (current < best_score) {
        best_score = current;
        best_tree = tree;
      }
    }
  }
  return best_tree;
}

}  // namespace

Result<Scene> InitialScene(const SynthesisProblem& problem, const Grammar& grammar,
                           const ClipLibrary& library, const SceneEvaluator& evaluator,
                           const SamplerOptions& options, std::span<const uint32_t> supplied) {
  auto is_supplied = [&](uint32_t c) {
    return std::find(supplied.begin(), supplied.end(), c) != supplied.end();
  };
  Scene scene;
  RandomDeriver deriver(grammar, options.max_actions);
  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  for (uint32_t c = 0; c < problem.characters.size(); ++c) {
    const CharacterProblem& p = problem.characters[c];
    const SymbolId start = grammar.find_symbol(p.start_symbol);
    if (start == kNoSymbol || grammar.augmented_start(start) == kNoSymbol) {
      return MakeError(ErrorCode::kInvalidInput, "character " + p.id + ": '" + p.start_symbol +
                                                     "' is not a start symbol of the grammar");
    }
    for (const std::string& symbol : p.role) {
      const SymbolId t = grammar.find_symbol(symbol);
      if (t == kNoSymbol || !grammar.is_terminal(t) || library.clips_of_symbol[t].empty()) {
        return MakeError(ErrorCode::kInvalidInput, "character " + p.id + ": the role needs '" +
                                                       symbol +
                                                       "', which has no clip in the library");
      }
    }
    if (is_supplied(c)) {  // the caller restores it (an incremental update): no bootstrap
      scene.characters.emplace_back();
      continue;
    }
    auto tree = BootstrapTree(c, p, start, grammar, deriver, library, evaluator, options, rng);
    if (!tree.ok())
      return MakeError(ErrorCode::kInvalidInput, "character " + p.id + ": " + tree.error().message);
    CharacterState state;
    state.tree = std::move(tree.value());
    state.actions = state.tree.Leaves();
    for (SymbolId a : state.actions) {
      const std::vector<uint32_t>& pool = library.clips_of_symbol[a];
      if (pool.empty()) {
        return MakeError(ErrorCode::kInvalidInput,
                         "character " + p.id + ": the grammar derived '" + grammar.symbol_name(a) +
                             "', which has no clip in the library (every terminal needs one)");
      }
      state.clips.push_back(pool[UniformIndex(rng, pool.size())]);
    }
    scene.characters.push_back(std::move(state));
  }
  evaluator.InstantiateAll(scene, supplied);
  return scene;
}

}  // namespace mogra
