#include "grammars/determinism.h"

#include <algorithm>
#include <map>

namespace mogra {
namespace {

// FIRST of rhs[from..] into `mask` (terminal_count() + 1 wide); returns whether it is nullable.
bool FirstOfSuffix(const Grammar& g, std::span<const SymbolId> rhs, size_t from,
                   std::vector<uint8_t>& mask) {
  for (size_t i = from; i < rhs.size(); ++i) {
    for (SymbolId t = 0; t < g.terminal_count(); ++t) {
      if (g.first_contains(rhs[i], t)) mask[t] = 1;
    }
    if (!g.nullable(rhs[i])) return false;
  }
  return true;
}

std::string LookaheadNames(const Grammar& g, const std::vector<SymbolId>& lookaheads) {
  std::string text;
  for (SymbolId t : lookaheads) {
    text += (text.empty() ? "" : ", ") +
            (t == g.terminal_count() ? std::string("end of input") : g.symbol_name(t));
  }
  return text;
}

std::vector<SymbolId> MaskToList(const std::vector<uint8_t>& mask) {
  std::vector<SymbolId> list;
  for (SymbolId t = 0; t < mask.size(); ++t) {
    if (mask[t]) list.push_back(t);
  }
  return list;
}

void AddConflict(std::vector<GrammarConflict>& conflicts, GrammarConflict conflict) {
  std::sort(conflict.productions.begin(), conflict.productions.end());
  for (GrammarConflict& existing : conflicts) {
    if (existing.kind == conflict.kind && existing.productions == conflict.productions) {
      for (SymbolId t : conflict.lookaheads) {
        if (std::find(existing.lookaheads.begin(), existing.lookaheads.end(), t) ==
            existing.lookaheads.end()) {
          existing.lookaheads.push_back(t);
        }
      }
      std::sort(existing.lookaheads.begin(), existing.lookaheads.end());
      return;
    }
  }
  conflicts.push_back(std::move(conflict));
}

std::string ConflictText(const Grammar& g, const GrammarConflict& c) {
  std::string productions;
  for (uint32_t p : c.productions)
    productions += (productions.empty() ? "'" : " and '") + ProductionText(g, p) + "'";
  const std::string on = LookaheadNames(g, c.lookaheads);
  switch (c.kind) {
    case GrammarConflict::Kind::kFirstFirst:
      return productions + " both start with " + on;
    case GrammarConflict::Kind::kFirstFollow:
      return productions + ": one derives ε and " + on + " can both start the other and follow it";
    case GrammarConflict::Kind::kShiftReduce:
      return "shift/reduce on " + on + ": " + productions;
    case GrammarConflict::Kind::kReduceReduce:
      return "reduce/reduce on " + on + ": " + productions;
  }
  return productions;
}

std::vector<GrammarConflict> Ll1Conflicts(const Grammar& g, const std::vector<uint8_t>& follow) {
  const uint32_t width = g.terminal_count() + 1;
  std::vector<GrammarConflict> conflicts;
  for (SymbolId a = g.terminal_count(); a < g.user_symbol_count(); ++a) {
    auto alternatives = g.productions_of(a);
    for (size_t i = 0; i < alternatives.size(); ++i) {
      for (size_t j = i + 1; j < alternatives.size(); ++j) {
        std::vector<uint8_t> fi(width, 0), fj(width, 0);
        bool ni = FirstOfSuffix(g, g.rhs(alternatives[i]), 0, fi);
        bool nj = FirstOfSuffix(g, g.rhs(alternatives[j]), 0, fj);
        std::vector<uint8_t> both(width, 0), with_follow(width, 0);
        for (uint32_t t = 0; t < width; ++t) {
          both[t] = fi[t] && fj[t];
          const uint8_t f = follow[static_cast<size_t>(a - g.terminal_count()) * width + t];
          with_follow[t] = f && ((ni && (fj[t] || nj)) || (nj && fi[t]));
        }
        for (auto [mask, kind] : {std::pair{&both, GrammarConflict::Kind::kFirstFirst},
                                  std::pair{&with_follow, GrammarConflict::Kind::kFirstFollow}}) {
          std::vector<SymbolId> on = MaskToList(*mask);
          if (on.empty()) continue;
          GrammarConflict c{kind, {alternatives[i], alternatives[j]}, on, ""};
          c.text = ConflictText(g, c);
          conflicts.push_back(std::move(c));
        }
      }
    }
  }
  return conflicts;
}

// Canonical LR(1) collection for the augmented symbol `augmented`.
class Lr1Builder {
 public:
  Lr1Builder(const Grammar& g, uint32_t max_states)
      : g_(g), width_(g.terminal_count() + 1), max_states_(max_states) {
    for (uint32_t p = 0; p < g.productions().size(); ++p) {
      base_.push_back(static_cast<uint32_t>(production_of_.size()));
      for (uint32_t d = 0; d <= g.productions()[p].rhs_size; ++d) production_of_.push_back(p);
    }
  }

  DeterminismReport::LrResult Run(SymbolId start) {
    DeterminismReport::LrResult result;
    result.start = start;
    const SymbolId augmented = g_.augmented_start(start);
    std::vector<uint32_t> kernel;
    for (uint32_t p : g_.productions_of(augmented))
      kernel.push_back(Item(base_[p], g_.terminal_count()));
    std::sort(kernel.begin(), kernel.end());
    std::map<std::vector<uint32_t>, uint32_t> ids;
    std::vector<std::vector<uint32_t>> kernels{kernel};
    ids.emplace(kernel, 0);
    for (uint32_t s = 0; s < kernels.size(); ++s) {
      if (kernels.size() > max_states_) {
        result.lr1 = false;
        result.conflicts.push_back(GrammarConflict{
            GrammarConflict::Kind::kShiftReduce,
            {},
            {},
            "analysis stopped: more than " + std::to_string(max_states_) + " LR(1) states"});
        break;
      }
      std::vector<uint32_t> state = Closure(kernels[s]);
      FindConflicts(state, result.conflicts);
      std::map<SymbolId, std::vector<uint32_t>> gotos;
      for (uint32_t item : state) {
        SymbolId next = Next(item);
        if (next != kNoSymbol) gotos[next].push_back(item + width_);  // dot + 1, same lookahead
      }
      for (auto& [symbol, next_kernel] : gotos) {
        std::sort(next_kernel.begin(), next_kernel.end());
        next_kernel.erase(std::unique(next_kernel.begin(), next_kernel.end()), next_kernel.end());
        if (ids.emplace(next_kernel, static_cast<uint32_t>(kernels.size())).second)
          kernels.push_back(next_kernel);
      }
    }
    result.states = static_cast<uint32_t>(kernels.size());
    for (GrammarConflict& c : result.conflicts) {
      if (c.text.empty()) c.text = ConflictText(g_, c);
    }
    result.lr1 = result.lr1 && result.conflicts.empty();
    return result;
  }

 private:
  uint32_t Item(uint32_t dotted, uint32_t lookahead) const { return dotted * width_ + lookahead; }
  uint32_t Dotted(uint32_t item) const { return item / width_; }
  uint32_t Lookahead(uint32_t item) const { return item % width_; }
  SymbolId Next(uint32_t item) const {
    uint32_t dotted = Dotted(item), p = production_of_[dotted], d = dotted - base_[p];
    return d < g_.productions()[p].rhs_size ? g_.rhs(p)[d] : kNoSymbol;
  }

  std::vector<uint32_t> Closure(const std::vector<uint32_t>& kernel) const {
    std::vector<uint8_t> in(production_of_.size() * width_, 0);
    std::vector<uint32_t> items = kernel;
    for (uint32_t item : items) in[item] = 1;
    std::vector<uint8_t> first(width_);
    for (size_t k = 0; k < items.size(); ++k) {
      const uint32_t item = items[k];
      const SymbolId next = Next(item);
      if (next == kNoSymbol || g_.is_terminal(next)) continue;
      const uint32_t dotted = Dotted(item), p = production_of_[dotted], d = dotted - base_[p];
      std::fill(first.begin(), first.end(), 0);
      if (FirstOfSuffix(g_, g_.rhs(p), d + 1, first)) first[Lookahead(item)] = 1;
      for (uint32_t q : g_.productions_of(next)) {
        for (uint32_t t = 0; t < width_; ++t) {
          if (!first[t]) continue;
          uint32_t added = Item(base_[q], t);
          if (!in[added]) {
            in[added] = 1;
            items.push_back(added);
          }
        }
      }
    }
    return items;
  }

  void FindConflicts(const std::vector<uint32_t>& state,
                     std::vector<GrammarConflict>& conflicts) const {
    for (uint32_t t = 0; t < width_; ++t) {
      std::vector<uint32_t> shifts, reduces;
      for (uint32_t item : state) {
        const SymbolId next = Next(item);
        const uint32_t p = production_of_[Dotted(item)];
        if (next == t && t < g_.terminal_count()) shifts.push_back(p);
        if (next == kNoSymbol && Lookahead(item) == t) reduces.push_back(p);
      }
      std::sort(reduces.begin(), reduces.end());
      reduces.erase(std::unique(reduces.begin(), reduces.end()), reduces.end());
      if (reduces.size() > 1) {
        AddConflict(conflicts,
                    GrammarConflict{GrammarConflict::Kind::kReduceReduce, reduces, {t}, ""});
      }
      if (!reduces.empty() && !shifts.empty()) {
        std::vector<uint32_t> involved = reduces;
        for (uint32_t p : shifts) {
          if (std::find(involved.begin(), involved.end(), p) == involved.end())
            involved.push_back(p);
        }
        AddConflict(conflicts,
                    GrammarConflict{GrammarConflict::Kind::kShiftReduce, involved, {t}, ""});
      }
    }
  }

  const Grammar& g_;
  const uint32_t width_, max_states_;
  std::vector<uint32_t> base_, production_of_;
};

}  // namespace

std::vector<uint8_t> FollowSets(const Grammar& g) {
  const uint32_t width = g.terminal_count() + 1, t0 = g.terminal_count();
  std::vector<uint8_t> follow(static_cast<size_t>(g.nonterminal_count()) * width, 0);
  for (SymbolId s : g.starts())
    follow[static_cast<size_t>(s - t0) * width + g.terminal_count()] = 1;
  std::vector<uint8_t> first(width);
  for (bool changed = true; changed;) {
    changed = false;
    for (uint32_t p = 0; p < g.user_production_count(); ++p) {
      auto rhs = g.rhs(p);
      const SymbolId lhs = g.productions()[p].lhs;
      for (size_t d = 0; d < rhs.size(); ++d) {
        if (g.is_terminal(rhs[d])) continue;
        std::fill(first.begin(), first.end(), 0);
        const bool nullable_rest = FirstOfSuffix(g, rhs, d + 1, first);
        uint8_t* target = &follow[static_cast<size_t>(rhs[d] - t0) * width];
        const uint8_t* from_lhs = &follow[static_cast<size_t>(lhs - t0) * width];
        for (uint32_t t = 0; t < width; ++t) {
          const uint8_t bit = first[t] || (nullable_rest && from_lhs[t]);
          if (bit && !target[t]) target[t] = 1, changed = true;
        }
      }
    }
  }
  return follow;
}

DeterminismReport AnalyzeDeterminism(const Grammar& grammar, uint32_t max_states) {
  DeterminismReport report;
  report.ll1_conflicts = Ll1Conflicts(grammar, FollowSets(grammar));
  report.ll1 = report.ll1_conflicts.empty();
  Lr1Builder builder(grammar, max_states);
  for (SymbolId s : grammar.starts()) report.lr1.push_back(builder.Run(s));
  if (grammar.starts().size() > 1) report.lr1.push_back(builder.Run(kNoSymbol));
  return report;
}

}  // namespace mogra
