// SceneEvaluator's construction: the per-terminal tables (free, shot, ball and standing symbols,
// the clips that turn to face a mark), who reads whom (readers_, dependents_, the order marks
// are instantiated in), the index rows behind g_smooth's seam cost. The evaluator's other
// concepts have a file each: scene_instantiate.cpp (splicing Y), scene_sampling.cpp (the scene
// at a frame), scene_constraints.cpp (the constraint errors), scene_energy.cpp (−log P).
#include "synth/scene.h"

#include "synth/role_matching.h"

namespace mogra {

bool IsShotSymbol(const std::string& name) {
  return name == "shoot" || name == "layup";
}

SceneEvaluator::SceneEvaluator(const SynthesisProblem& problem, const Grammar& grammar,
                               const ClipLibrary& library, const ClipTracks& tracks,
                               const TransitionIndex* index, const SynthesisWeights& weights)
    : problem_(problem),
      grammar_(grammar),
      library_(library),
      tracks_(tracks),
      index_(index),
      weights_(weights) {
  free_symbol_.assign(grammar.terminal_count(), 0);
  for (const std::string& name : weights.free_symbols) {
    const SymbolId t = grammar.find_symbol(name);
    if (t != kNoSymbol && grammar.is_terminal(t)) free_symbol_[t] = 1;
  }
  for (const CharacterProblem& character : problem.characters)
    role_ids_.push_back(RoleIds(grammar, character.role));
  // readers_[c]: the characters whose own terms read c's position (their rules' targets).
  const size_t n = problem.characters.size();
  readers_.assign(n, {});
  for (uint32_t k = 0; k < n; ++k) {
    const CharacterProblem& pk = problem.characters[k];
    for (uint32_t c = 0; c < n; ++c) {
      if (c == k) continue;
      bool reads =
          pk.marks == c || (pk.marks == kNoCharacter && pk.team != problem.characters[c].team);
      for (const ActionConstraint& constraint : pk.constraints) reads |= constraint.target == c;
      for (const SynchConstraint& sy : problem.synchs)
        reads |= sy.character_a == k && sy.character_b == c;
      if (reads) readers_[c].push_back(k);
    }
  }
  // dependents_[m]: the marking defenders, whose splicing turns them towards m. Marks are
  // spliced first.
  dependents_.assign(n, {});
  for (uint32_t c = 0; c < n; ++c) {
    const uint32_t m = problem.characters[c].marks;
    if (m != kNoCharacter && m < n && m != c) dependents_[m].push_back(c);
  }
  for (int pass = 0; pass < 2; ++pass) {
    for (uint32_t c = 0; c < n; ++c) {
      const bool marks = problem.characters[c].marks != kNoCharacter;
      if (marks == (pass == 1)) instantiation_order_.push_back(c);
    }
  }
  shot_symbol_.assign(grammar.terminal_count(), 0);
  steer_to_mark_.assign(grammar.terminal_count(), 0);
  for (SymbolId t = 0; t < grammar.terminal_count(); ++t) {
    shot_symbol_[t] = IsShotSymbol(grammar.symbol_name(t));
    // Clips that turn to face the mark: waiting and moving about (the free symbols) and those
    // with a dir(opponent) rule (run†, walk†, block); a push faces the screener instead.
    bool faces = free_symbol_[t] != 0;
    for (const SemanticRule& rule : grammar.terminal_info(t).rules)
      faces |= rule.function == RuleFunction::kDir && rule.target == "opponent";
    steer_to_mark_[t] = faces;
  }
  ball_symbol_.assign(grammar.terminal_count(), 0);
  for (const std::string& name : weights.ball_symbols) {
    const SymbolId t = grammar.find_symbol(name);
    if (t != kNoSymbol && grammar.is_terminal(t)) ball_symbol_[t] = 1;
  }
  standing_symbol_.assign(grammar.terminal_count(), 0);
  if (const SymbolId idle = grammar.find_symbol("idle");
      idle != kNoSymbol && grammar.is_terminal(idle))
    standing_symbol_[idle] = 1;
  changed_.assign(n, 0);
  body_a_.resize(tracks.body_points);
  body_b_.resize(tracks.body_points);
  parser_ = std::make_unique<EarleyParser>(grammar);
  rows_.assign(library.clips.size(), -1);
  for (size_t i = 0; i < library.clips.size(); ++i) {
    if (library.clips[i].index_row >= 0) {
      rows_[i] = library.clips[i].index_row;
    } else if (index) {
      if (auto row = index->RowOf(library.clips[i].clip_id)) rows_[i] = static_cast<int32_t>(*row);
    }
  }
}

double SceneEvaluator::SeamCost(uint32_t clip_a, uint32_t clip_b) const {
  if (!index_ || rows_[clip_a] < 0 || rows_[clip_b] < 0) return 0.0;
  return index_->Cost(static_cast<uint32_t>(rows_[clip_a]), static_cast<uint32_t>(rows_[clip_b]));
}

}  // namespace mogra
