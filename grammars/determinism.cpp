#include "grammars/determinism.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>
#include <unordered_set>

#include "grammars/set_propagation.h"

namespace mogra {
namespace {

// Terminal sets as bits over terminal_count() + 1 columns (the last is end of input).
using Bits = std::vector<uint64_t>;

bool Test(const uint64_t* bits, uint32_t t) {
  return (bits[t / 64] >> (t % 64)) & 1u;
}
void Set(uint64_t* bits, uint32_t t) {
  bits[t / 64] |= uint64_t{1} << (t % 64);
}
// a |= b; returns whether a changed.
bool Merge(uint64_t* a, const uint64_t* b, uint32_t words) {
  uint64_t changed = 0;
  for (uint32_t w = 0; w < words; ++w) {
    changed |= b[w] & ~a[w];
    a[w] |= b[w];
  }
  return changed != 0;
}
template <class F>
void ForEachBit(const uint64_t* bits, uint32_t words, F&& f) {
  for (uint32_t w = 0; w < words; ++w) {
    for (uint64_t rest = bits[w]; rest; rest &= rest - 1)
      f(w * 64 + static_cast<uint32_t>(__builtin_ctzll(rest)));
  }
}

// FIRST of rhs[from..] into `set` (OR); returns whether that suffix is nullable.
bool FirstOfSuffix(const Grammar& g, std::span<const SymbolId> rhs, size_t from, uint64_t* set) {
  for (size_t i = from; i < rhs.size(); ++i) {
    const auto first = g.first_set(rhs[i]);
    for (size_t w = 0; w < first.size(); ++w) set[w] |= first[w];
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

std::string ConflictText(const Grammar& g, const GrammarConflict& c) {
  std::string productions;
  for (uint32_t p : c.productions)
    productions += (productions.empty() ? "'" : " and '") + ProductionText(g, p) + "'";
  if (c.more_productions > 0) productions += " and " + std::to_string(c.more_productions) + " more";
  const std::string on = LookaheadNames(g, c.lookaheads);
  switch (c.kind) {
    case GrammarConflict::Kind::kFirstFirst:
      return productions + (c.productions.size() + c.more_productions > 2 ? " all" : " both") +
             " start with " + on;
    case GrammarConflict::Kind::kFirstFollow:
      return productions + ": one derives ε and " + on + " can both start another and follow it";
    case GrammarConflict::Kind::kShiftReduce:
      return "shift/reduce on " + on + ": " + productions;
    case GrammarConflict::Kind::kReduceReduce:
      return "reduce/reduce on " + on + ": " + productions;
  }
  return productions;
}

// Productions of one table cell or lookahead, the first kMaxListedProductions kept, all counted.
struct CappedList {
  std::vector<uint32_t> listed;
  uint32_t total = 0;
  void Add(uint32_t production) {
    if (!listed.empty() && listed.back() == production) return;  // an alternative enters once
    ++total;
    if (listed.size() < kMaxListedProductions) listed.push_back(production);
  }
  void Clear() {
    listed.clear();
    total = 0;
  }
};

// Conflicts keyed by kind and production set; a conflict found again on another lookahead gains
// that lookahead. At most kMaxListedConflicts are kept; count() counts them all.
class ConflictList {
 public:
  explicit ConflictList(const Grammar& g) : g_(g) {}

  // `productions` sorted and unique (the listed part), `total` all of them.
  void Add(GrammarConflict::Kind kind, const std::vector<uint32_t>& productions, uint32_t total,
           SymbolId lookahead) {
    std::string key(1, static_cast<char>(kind));
    key.append(reinterpret_cast<const char*>(&total), sizeof total);
    key.append(reinterpret_cast<const char*>(productions.data()),
               productions.size() * sizeof(uint32_t));
    const auto [it, fresh] = index_.emplace(std::move(key), conflicts_.size());
    if (!fresh) {
      if (it->second < conflicts_.size()) {
        std::vector<SymbolId>& on = conflicts_[it->second].lookaheads;
        if (std::find(on.begin(), on.end(), lookahead) == on.end()) on.push_back(lookahead);
      }
      return;
    }
    ++count_;
    if (conflicts_.size() >= kMaxListedConflicts) {
      it->second = SIZE_MAX;  // counted, not listed
      return;
    }
    conflicts_.push_back(GrammarConflict{
        kind, productions, {lookahead}, static_cast<uint32_t>(total - productions.size()), ""});
  }

  uint64_t count() const { return count_; }
  std::vector<GrammarConflict> Take() {
    for (GrammarConflict& c : conflicts_) {
      std::sort(c.lookaheads.begin(), c.lookaheads.end());
      c.text = ConflictText(g_, c);
    }
    return std::move(conflicts_);
  }

 private:
  const Grammar& g_;
  std::vector<GrammarConflict> conflicts_;
  std::unordered_map<std::string, size_t> index_;
  uint64_t count_ = 0;
};

// LL(1): the prediction table M[A, t] holds the alternatives of A that FIRST predicts on t, and
// the nullable ones on every t in FOLLOW(A); a cell with two or more alternatives is a conflict
// (FIRST/FOLLOW when a nullable alternative is among them). Cells with the same alternatives are
// one conflict on several lookaheads. O(alternatives × terminals / 64) per nonterminal.
void Ll1Conflicts(const Grammar& g, DeterminismReport& report) {
  const uint32_t width = g.terminal_count() + 1, words = FollowWords(g);
  const std::vector<uint64_t> follow = FollowSets(g);
  ConflictList conflicts(g);
  std::vector<CappedList> cell(width);  // alternatives predicted through FIRST
  std::vector<uint32_t> touched, nullable_alternatives;
  Bits first(words), lookaheads(words);
  CappedList merged;
  for (SymbolId a = g.terminal_count(); a < g.user_symbol_count(); ++a) {
    nullable_alternatives.clear();
    for (uint32_t q : g.productions_of(a)) {
      std::fill(first.begin(), first.end(), 0);
      if (FirstOfSuffix(g, g.rhs(q), 0, first.data())) nullable_alternatives.push_back(q);
      ForEachBit(first.data(), words, [&](uint32_t t) {
        if (cell[t].total == 0) touched.push_back(t);
        cell[t].Add(q);
      });
    }
    // The cells to look at: those FIRST filled, and FOLLOW(A) when some alternative is nullable.
    std::fill(lookaheads.begin(), lookaheads.end(), 0);
    for (uint32_t t : touched) Set(lookaheads.data(), t);
    const uint64_t* follow_a = &follow[static_cast<size_t>(a - g.terminal_count()) * words];
    if (!nullable_alternatives.empty()) Merge(lookaheads.data(), follow_a, words);
    ForEachBit(lookaheads.data(), words, [&](uint32_t t) {
      const bool via_follow = !nullable_alternatives.empty() && Test(follow_a, t);
      if (!via_follow) {
        if (cell[t].total > 1) {
          conflicts.Add(GrammarConflict::Kind::kFirstFirst, cell[t].listed, cell[t].total, t);
        }
        return;
      }
      // Both lists are in production order; merge them (an alternative can be in both).
      merged.Clear();
      size_t i = 0, j = 0;
      const std::vector<uint32_t>& f = cell[t].listed;
      while (i < f.size() || j < nullable_alternatives.size()) {
        const bool take_f =
            j == nullable_alternatives.size() || (i < f.size() && f[i] <= nullable_alternatives[j]);
        const uint32_t q = take_f ? f[i] : nullable_alternatives[j];
        if (take_f && j < nullable_alternatives.size() && nullable_alternatives[j] == q) ++j;
        take_f ? ++i : ++j;
        merged.Add(q);
      }
      // Alternatives past the listed FIRST ones are counted, not merged.
      merged.total += cell[t].total - static_cast<uint32_t>(f.size());
      if (merged.total > 1) {
        conflicts.Add(GrammarConflict::Kind::kFirstFollow, merged.listed, merged.total, t);
      }
    });
    for (uint32_t t : touched) cell[t].Clear();
    touched.clear();
  }
  report.ll1_conflict_count = conflicts.count();
  report.ll1_conflicts = conflicts.Take();
  report.ll1 = report.ll1_conflict_count == 0;
}

// Canonical LR(1) collection (Knuth) for one augmented start symbol. A state is a set of items
// (dotted production, lookahead); items are kept grouped by dotted production with their
// lookaheads as one bit set, which is the same set of states, found with word operations.
class Lr1Builder {
 public:
  Lr1Builder(const Grammar& g, const DeterminismLimits& limits)
      : g_(g),
        width_(g.terminal_count() + 1),
        words_((width_ + 63) / 64),
        limits_(limits),
        item_cap_(std::min<uint64_t>(limits.max_items, limits.max_item_word_operations / words_)) {
    for (uint32_t p = 0; p < g.productions().size(); ++p) {
      base_.push_back(static_cast<uint32_t>(production_of_.size()));
      for (uint32_t d = 0; d <= g.productions()[p].rhs_size; ++d) production_of_.push_back(p);
    }
    slot_.assign(production_of_.size(), kNoSlot);
  }

  DeterminismReport::LrResult Run(SymbolId start) {
    DeterminismReport::LrResult result;
    result.start = start;
    ConflictList conflicts(g_);
    // Each state is stored once, as its kernel's key (see Key), in discovery order.
    std::unordered_set<std::string> states;
    std::vector<const std::string*> order;
    {
      Kernel first;
      for (uint32_t p : g_.productions_of(g_.augmented_start(start))) {
        first.dotted.push_back(base_[p]);
        first.lookaheads.resize(first.lookaheads.size() + words_, 0);
        Set(&first.lookaheads[first.lookaheads.size() - words_], g_.terminal_count());
      }
      order.push_back(&*states.insert(Key(first)).first);
    }
    uint64_t items = 0, stored_words = 0;
    std::unordered_map<SymbolId, Kernel> gotos;
    std::vector<SymbolId> symbols;
    for (size_t s = 0; s < order.size(); ++s) {
      if (order.size() > limits_.max_states) {
        result.skipped = "more than " + std::to_string(limits_.max_states) + " states";
        break;
      }
      if (!Closure(*order[s], items)) {
        result.skipped = items > item_cap_
                             ? "more than " + std::to_string(item_cap_) + " items"
                             : "a closure of more than " +
                                   std::to_string(limits_.max_item_words / words_) + " items";
        break;
      }
      FindConflicts(conflicts);
      // Successor kernels: advance the dot over each symbol (distinct items stay distinct).
      gotos.clear();
      for (uint32_t dotted : closure_) {
        const SymbolId next = Next(dotted);
        if (next == kNoSymbol) continue;
        Kernel& k = gotos[next];
        k.dotted.push_back(dotted + 1);
        const uint64_t* la = Lookaheads(dotted);
        k.lookaheads.insert(k.lookaheads.end(), la, la + words_);
      }
      ClearClosure();
      symbols.clear();
      for (const auto& [symbol, kernel] : gotos) symbols.push_back(symbol);
      std::sort(symbols.begin(), symbols.end());
      for (SymbolId symbol : symbols) {
        const auto [it, fresh] = states.insert(Key(Sorted(std::move(gotos[symbol]))));
        if (!fresh) continue;
        stored_words += it->size() / 8;
        order.push_back(&*it);
      }
      if (stored_words > limits_.max_item_words) {
        result.skipped =
            "more than " + std::to_string(limits_.max_item_words / (1 + words_)) + " kernel items";
        break;
      }
    }
    ClearClosure();
    result.states = static_cast<uint32_t>(std::min<size_t>(order.size(), UINT32_MAX));
    result.conflict_count = conflicts.count();
    result.conflicts = conflicts.Take();
    result.lr1 = result.skipped.empty() && result.conflict_count == 0;
    return result;
  }

 private:
  static constexpr uint32_t kNoSlot = UINT32_MAX;

  struct Kernel {
    std::vector<uint32_t> dotted;      // sorted, unique
    std::vector<uint64_t> lookaheads;  // words_ per dotted item, in the same order
  };

  SymbolId Next(uint32_t dotted) const {
    const uint32_t p = production_of_[dotted], d = dotted - base_[p];
    return d < g_.productions()[p].rhs_size ? g_.rhs(p)[d] : kNoSymbol;
  }
  uint64_t* Lookaheads(uint32_t dotted) {
    return &pool_[static_cast<size_t>(slot_[dotted]) * words_];
  }

  // A kernel sorted by dotted item (its items are distinct), so that equal states have equal keys.
  Kernel Sorted(Kernel k) const {
    std::vector<uint32_t> order(k.dotted.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](uint32_t a, uint32_t b) { return k.dotted[a] < k.dotted[b]; });
    Kernel out;
    for (uint32_t i : order) {
      const uint64_t* la = &k.lookaheads[static_cast<size_t>(i) * words_];
      out.dotted.push_back(k.dotted[i]);
      out.lookaheads.insert(out.lookaheads.end(), la, la + words_);
    }
    return out;
  }
  // Key layout: per item, its dotted index (4 bytes) and lookahead words (8 × words_ bytes).
  size_t KeyItemBytes() const { return sizeof(uint32_t) + words_ * sizeof(uint64_t); }
  std::string Key(const Kernel& k) const {
    std::string key;
    key.reserve(k.dotted.size() * KeyItemBytes());
    for (size_t i = 0; i < k.dotted.size(); ++i) {
      key.append(reinterpret_cast<const char*>(&k.dotted[i]), sizeof(uint32_t));
      key.append(reinterpret_cast<const char*>(&k.lookaheads[i * words_]),
                 words_ * sizeof(uint64_t));
    }
    return key;
  }

  // Adds `dotted` with lookaheads `la` to the closure; returns whether anything was new.
  bool AddToClosure(uint32_t dotted, const uint64_t* la) {
    if (slot_[dotted] == kNoSlot) {
      slot_[dotted] = static_cast<uint32_t>(closure_.size());
      closure_.push_back(dotted);
      pool_.resize(pool_.size() + words_, 0);
    }
    return Merge(Lookaheads(dotted), la, words_);
  }
  void ClearClosure() {
    for (uint32_t dotted : closure_) slot_[dotted] = kNoSlot;
    closure_.clear();
    pool_.clear();
  }

  // Closure of a kernel into closure_ / pool_: for an item A -> α . B β with lookaheads L, every
  // B -> . γ gets FIRST(β), and L when β is nullable; repeated until nothing grows. `items`
  // counts the items added (or merged into) over the whole run against item_cap_; one closure's
  // lookahead sets are bounded by max_item_words.
  bool Closure(const std::string& kernel, uint64_t& items) {
    std::vector<uint32_t> work;
    std::vector<uint64_t> la(words_);
    for (size_t at = 0; at < kernel.size(); at += KeyItemBytes()) {
      uint32_t dotted = 0;
      std::memcpy(&dotted, kernel.data() + at, sizeof dotted);
      std::memcpy(la.data(), kernel.data() + at + sizeof dotted, words_ * sizeof(uint64_t));
      AddToClosure(dotted, la.data());
      work.push_back(dotted);
    }
    Bits spread(words_);
    while (!work.empty()) {
      const uint32_t dotted = work.back();
      work.pop_back();
      const SymbolId next = Next(dotted);
      if (next == kNoSymbol || g_.is_terminal(next)) continue;
      const uint32_t p = production_of_[dotted], d = dotted - base_[p];
      std::fill(spread.begin(), spread.end(), 0);
      if (FirstOfSuffix(g_, g_.rhs(p), d + 1, spread.data()))
        Merge(spread.data(), Lookaheads(dotted), words_);
      for (uint32_t q : g_.productions_of(next)) {
        if (AddToClosure(base_[q], spread.data())) work.push_back(base_[q]);
        if (++items > item_cap_ || closure_.size() * words_ > limits_.max_item_words) return false;
      }
    }
    return true;
  }

  // Shift/reduce and reduce/reduce conflicts of the closure: one pass finds the clashing
  // lookaheads, a second lists the productions of each.
  void FindConflicts(ConflictList& conflicts) {
    Bits shifts(words_), reduced(words_), clash(words_);
    for (uint32_t dotted : closure_) {
      const SymbolId next = Next(dotted);
      if (next != kNoSymbol && g_.is_terminal(next)) Set(shifts.data(), next);
      if (next != kNoSymbol) continue;
      const uint64_t* la = Lookaheads(dotted);
      for (uint32_t w = 0; w < words_; ++w) {
        clash[w] |= reduced[w] & la[w];
        reduced[w] |= la[w];
      }
    }
    bool any = false;
    for (uint32_t w = 0; w < words_; ++w) any |= (clash[w] |= reduced[w] & shifts[w]) != 0;
    if (!any) return;
    std::unordered_map<uint32_t, std::pair<CappedList, CappedList>> on;  // reduces, shifts
    for (uint32_t dotted : closure_) {
      const SymbolId next = Next(dotted);
      const uint32_t p = production_of_[dotted];
      if (next == kNoSymbol) {
        const uint64_t* la = Lookaheads(dotted);
        for (uint32_t w = 0; w < words_; ++w) {
          for (uint64_t rest = la[w] & clash[w]; rest; rest &= rest - 1)
            on[w * 64 + static_cast<uint32_t>(__builtin_ctzll(rest))].first.Add(p);
        }
      } else if (g_.is_terminal(next) && Test(clash.data(), next)) {
        on[next].second.Add(p);
      }
    }
    std::vector<uint32_t> terminals;
    terminals.reserve(on.size());
    for (const auto& [t, lists] : on) terminals.push_back(t);
    std::sort(terminals.begin(), terminals.end());
    for (uint32_t t : terminals) {
      CappedList& reduces = on[t].first;
      CappedList& shifting = on[t].second;
      std::sort(reduces.listed.begin(), reduces.listed.end());
      if (reduces.total > 1)
        conflicts.Add(GrammarConflict::Kind::kReduceReduce, reduces.listed, reduces.total, t);
      if (reduces.total > 0 && shifting.total > 0) {
        std::vector<uint32_t> involved = reduces.listed;
        involved.insert(involved.end(), shifting.listed.begin(), shifting.listed.end());
        std::sort(involved.begin(), involved.end());
        involved.erase(std::unique(involved.begin(), involved.end()), involved.end());
        const uint32_t total =
            reduces.total + shifting.total -
            static_cast<uint32_t>(reduces.listed.size() + shifting.listed.size() - involved.size());
        if (involved.size() > kMaxListedProductions) involved.resize(kMaxListedProductions);
        conflicts.Add(GrammarConflict::Kind::kShiftReduce, involved, total, t);
      }
    }
  }

  const Grammar& g_;
  const uint32_t width_, words_;
  const DeterminismLimits limits_;
  const uint64_t item_cap_;  // closure items: max_items, fewer when lookahead sets are wide (time)
  std::vector<uint32_t> base_, production_of_;
  // The closure being built: its dotted items, each one's slot of words_ lookahead words.
  std::vector<uint32_t> closure_, slot_;
  std::vector<uint64_t> pool_;
};

}  // namespace

uint32_t FollowWords(const Grammar& g) {
  return (g.terminal_count() + 1 + 63) / 64;
}

// FOLLOW(B) ⊇ FIRST(β) for every A -> α B β, ⊇ FOLLOW(A) when β is nullable, and start symbols
// are followed by the end of input (set_propagation.h solves the inclusions).
std::vector<uint64_t> FollowSets(const Grammar& g) {
  const uint32_t t0 = g.terminal_count(), words = FollowWords(g), n = g.nonterminal_count();
  std::vector<uint64_t> follow(static_cast<size_t>(n) * words, 0);
  const auto row = [&](SymbolId s) { return &follow[static_cast<size_t>(s - t0) * words]; };
  for (SymbolId s : g.starts()) Set(row(s), t0);
  std::vector<uint32_t> offsets(n + 1, 0), targets;
  std::vector<std::pair<uint32_t, uint32_t>> edges;  // B inherits FOLLOW(A): (B, A)
  for (uint32_t p = 0; p < g.user_production_count(); ++p) {
    auto rhs = g.rhs(p);
    const SymbolId lhs = g.productions()[p].lhs;
    for (size_t d = 0; d < rhs.size(); ++d) {
      if (g.is_terminal(rhs[d])) continue;
      if (FirstOfSuffix(g, rhs, d + 1, row(rhs[d])) && rhs[d] != lhs)
        edges.emplace_back(rhs[d] - t0, lhs - t0);
    }
  }
  for (const auto& [from, to] : edges) ++offsets[from + 1];
  for (uint32_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
  targets.resize(edges.size());
  std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (const auto& [from, to] : edges) targets[fill[from]++] = to;
  PropagateSets(offsets, targets, words, follow);
  return follow;
}

DeterminismReport AnalyzeDeterminism(const Grammar& grammar, const DeterminismLimits& limits) {
  DeterminismReport report;
  Ll1Conflicts(grammar, report);
  Lr1Builder builder(grammar, limits);
  for (SymbolId s : grammar.starts()) report.lr1.push_back(builder.Run(s));
  if (grammar.starts().size() > 1) report.lr1.push_back(builder.Run(kNoSymbol));
  return report;
}

}  // namespace mogra
