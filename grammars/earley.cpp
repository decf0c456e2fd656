#include "grammars/earley.h"

#include <algorithm>

namespace mogra {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

uint64_t Key(uint32_t dotted, uint32_t origin) {
  return (static_cast<uint64_t>(dotted) << 32) | origin;
}

uint64_t Hash(uint64_t key) {
  key ^= key >> 33;
  key *= 0xff51afd7ed558ccdULL;
  key ^= key >> 33;
  return key;
}

}  // namespace

std::vector<SymbolId> ActionIds(const Grammar& grammar, std::span<const std::string> actions) {
  std::vector<SymbolId> ids;
  ids.reserve(actions.size());
  for (const std::string& action : actions) {
    SymbolId s = grammar.find_symbol(action);
    ids.push_back(s != kNoSymbol && grammar.is_terminal(s) ? s : kNoSymbol);
  }
  return ids;
}

std::string JoinActions(const Grammar& grammar, std::span<const SymbolId> symbols) {
  std::string text;
  for (SymbolId s : symbols) {
    if (!text.empty()) text += ' ';
    text += s == kNoSymbol ? "?" : grammar.symbol_name(s);
  }
  return text;
}

EarleyParser::EarleyParser(const Grammar& grammar) : grammar_(grammar) {
  auto productions = grammar.productions();
  for (uint32_t p = 0; p < productions.size(); ++p) {
    dotted_base_.push_back(static_cast<uint32_t>(dotted_production_.size()));
    auto rhs = grammar.rhs(p);
    for (uint32_t d = 0; d <= rhs.size(); ++d) {
      dotted_production_.push_back(p);
      dotted_next_.push_back(d < rhs.size() ? rhs[d] : kNoSymbol);
    }
  }
  PrecomputeClosures();
  predicted_.assign(grammar.symbol_count(), 0);
  seen_keys_.assign(64, 0);
  seen_generation_.assign(64, 0);
}

void EarleyParser::PrecomputeClosures() {
  const uint32_t t = grammar_.terminal_count(), n = grammar_.nonterminal_count();
  closure_begin_.push_back(0);
  closure_predicts_.assign(static_cast<size_t>(n) * n, 0);
  std::vector<uint8_t> in_closure(dotted_production_.size());
  for (SymbolId a = t; a < grammar_.symbol_count(); ++a) {
    std::fill(in_closure.begin(), in_closure.end(), 0);
    std::vector<SymbolId> stack{a};
    closure_predicts_[static_cast<size_t>(a - t) * n + (a - t)] = 1;
    std::vector<uint32_t> added;
    while (!stack.empty()) {
      SymbolId b = stack.back();
      stack.pop_back();
      for (uint32_t p : grammar_.productions_of(b)) {
        // The dotted rules p.0, p.1, … as far as the nullable rule advances.
        for (uint32_t d = dotted_base_[p];; ++d) {
          if (!in_closure[d]) {
            in_closure[d] = 1;
            added.push_back(d);
          }
          SymbolId next = dotted_next_[d];
          if (next == kNoSymbol || grammar_.is_terminal(next)) break;
          uint8_t& predicts = closure_predicts_[static_cast<size_t>(a - t) * n + (next - t)];
          if (!predicts) {
            predicts = 1;
            stack.push_back(next);
          }
          if (!grammar_.nullable(next)) break;
        }
      }
    }
    closure_items_.insert(closure_items_.end(), added.begin(), added.end());
    closure_begin_.push_back(static_cast<uint32_t>(closure_items_.size()));
  }
}

void EarleyParser::StartSet() {
  set_begin_.push_back(static_cast<uint32_t>(items_.size()));
  ++generation_;
  current_set_size_ = 0;
  std::fill(predicted_.begin(), predicted_.end(), 0);
}

void EarleyParser::Add(uint32_t dotted, uint32_t origin) {
  if (2 * (size_t{current_set_size_} + 1) > seen_keys_.size()) {
    // Grow and rehash the current set's keys.
    size_t capacity = seen_keys_.size() * 2;
    seen_keys_.assign(capacity, 0);
    seen_generation_.assign(capacity, 0);
    for (uint32_t i = set_begin_.back(); i < items_.size(); ++i) {
      uint64_t key = Key(items_[i].dotted, items_[i].origin);
      size_t slot = Hash(key) & (capacity - 1);
      while (seen_generation_[slot] == generation_) slot = (slot + 1) & (capacity - 1);
      seen_keys_[slot] = key;
      seen_generation_[slot] = generation_;
    }
  }
  const uint64_t key = Key(dotted, origin);
  const size_t mask = seen_keys_.size() - 1;
  for (size_t slot = Hash(key) & mask;; slot = (slot + 1) & mask) {
    if (seen_generation_[slot] != generation_) {
      seen_generation_[slot] = generation_;
      seen_keys_[slot] = key;
      break;
    }
    if (seen_keys_[slot] == key) return;
  }
  items_.push_back(Item{dotted, origin});
  ++current_set_size_;
}

void EarleyParser::ProcessSet(uint32_t i, bool leo) {
  const uint32_t t = grammar_.terminal_count(), n = grammar_.nonterminal_count();
  for (uint32_t k = set_begin_[i]; k < items_.size(); ++k) {
    const Item item = items_[k];
    const SymbolId next = dotted_next_[item.dotted];
    if (next == kNoSymbol) {
      // Empty completions (origin i) were handled by the nullable rule at prediction time.
      if (item.origin != i)
        Complete(grammar_.productions()[dotted_production_[item.dotted]].lhs, item.origin, leo);
      continue;
    }
    if (grammar_.is_terminal(next)) continue;
    if (!predicted_[next]) {
      for (uint32_t c = closure_begin_[next - t]; c < closure_begin_[next - t + 1]; ++c) {
        Add(closure_items_[c], i);
      }
      const uint8_t* predicts = &closure_predicts_[static_cast<size_t>(next - t) * n];
      for (uint32_t b = 0; b < n; ++b) predicted_[t + b] |= predicts[b];
    }
    if (grammar_.nullable(next)) Add(item.dotted + 1, item.origin);
  }
}

void EarleyParser::Complete(SymbolId lhs, uint32_t origin, bool leo) {
  if (leo) {
    const LeoEntry entry = LeoFor(origin, lhs, 0);
    if (entry.dotted != kNone) {
      Add(entry.dotted, entry.origin);
      return;
    }
  }
  for (uint32_t index : WaitingFor(origin, lhs)) {
    const Item waiting = items_[index];
    Add(waiting.dotted + 1, waiting.origin);
  }
}

void EarleyParser::IndexWaiting(uint32_t i) {
  // Group the finished set's items by the nonterminal after their dot.
  waiting_begin_.push_back(static_cast<uint32_t>(waiting_.size()));
  scratch_.clear();
  for (uint32_t k = set_begin_[i]; k < items_.size(); ++k) {
    SymbolId next = dotted_next_[items_[k].dotted];
    if (next != kNoSymbol && !grammar_.is_terminal(next)) scratch_.push_back(k);
  }
  std::sort(scratch_.begin(), scratch_.end(), [&](uint32_t a, uint32_t b) {
    SymbolId sa = dotted_next_[items_[a].dotted], sb = dotted_next_[items_[b].dotted];
    return sa != sb ? sa < sb : a < b;
  });
  for (size_t k = 0; k < scratch_.size();) {
    SymbolId symbol = dotted_next_[items_[scratch_[k]].dotted];
    uint32_t begin = static_cast<uint32_t>(waiting_items_.size());
    while (k < scratch_.size() && dotted_next_[items_[scratch_[k]].dotted] == symbol) {
      waiting_items_.push_back(scratch_[k++]);
    }
    waiting_.push_back(Waiting{symbol, begin, static_cast<uint32_t>(waiting_items_.size())});
  }
}

std::span<const uint32_t> EarleyParser::WaitingFor(uint32_t set, SymbolId symbol) const {
  uint32_t end = set + 1 < waiting_begin_.size() ? waiting_begin_[set + 1]
                                                 : static_cast<uint32_t>(waiting_.size());
  for (uint32_t w = waiting_begin_[set]; w < end; ++w) {
    if (waiting_[w].symbol == symbol) {
      return {waiting_items_.data() + waiting_[w].begin, waiting_[w].end - waiting_[w].begin};
    }
  }
  return {};
}

// Leo's topmost item: when set `set` has exactly one item waiting for `symbol` and that item
// ends with it ([B -> β • symbol, k]), completing `symbol` from `set` deterministically completes
// B from k, and so on up the chain. The memo stores the chain's top, so a right-recursive chain
// is walked once instead of once per position. Entries are computed when a set is finished (for
// every symbol something waits for), so a later lookup in an earlier set is a short scan.
EarleyParser::LeoEntry EarleyParser::LeoFor(uint32_t set, SymbolId symbol, uint32_t depth) {
  const uint32_t end =
      set + 1 < leo_begin_.size() ? leo_begin_[set + 1] : static_cast<uint32_t>(leo_.size());
  for (uint32_t e = leo_begin_[set]; e < end; ++e) {
    if (leo_[e].symbol == symbol) return leo_[e];
  }
  LeoEntry entry{symbol, kNone, kNone};
  std::span<const uint32_t> waiting = WaitingFor(set, symbol);
  if (waiting.size() == 1 && dotted_next_[items_[waiting.front()].dotted + 1] == kNoSymbol) {
    const Item item = items_[waiting.front()];
    entry.dotted = item.dotted + 1;
    entry.origin = item.origin;
    // A chain inside one set (unit productions) is at most as long as there are nonterminals;
    // stopping early only means a plain completion, which is always correct.
    if (depth <= grammar_.nonterminal_count()) {
      const SymbolId lhs = grammar_.productions()[dotted_production_[item.dotted]].lhs;
      LeoEntry above = LeoFor(item.origin, lhs, depth + 1);
      if (above.dotted != kNone) {
        entry.dotted = above.dotted;
        entry.origin = above.origin;
      }
    }
  }
  if (set + 1 == leo_begin_.size()) leo_.push_back(entry);  // memoise in the set being finished
  return entry;
}

void EarleyParser::IndexLeo(uint32_t i) {
  leo_begin_.push_back(static_cast<uint32_t>(leo_.size()));
  const uint32_t end = static_cast<uint32_t>(waiting_.size());
  for (uint32_t w = waiting_begin_[i]; w < end; ++w) LeoFor(i, waiting_[w].symbol, 0);
}

uint32_t EarleyParser::BuildChart(std::span<const SymbolId> input, SymbolId start, bool leo) {
  items_.clear();
  set_begin_.clear();
  waiting_items_.clear();
  waiting_.clear();
  waiting_begin_.clear();
  leo_.clear();
  leo_begin_.clear();
  const SymbolId augmented = grammar_.augmented_start(start);
  StartSet();
  for (uint32_t p : grammar_.productions_of(augmented)) Add(dotted_base_[p], 0);
  for (uint32_t i = 0;; ++i) {
    ProcessSet(i, leo);
    IndexWaiting(i);
    if (leo) IndexLeo(i);
    if (i == input.size()) {
      set_begin_.push_back(static_cast<uint32_t>(items_.size()));
      return i;
    }
    const uint32_t scan_begin = set_begin_[i];
    const uint32_t scan_end = static_cast<uint32_t>(items_.size());
    const SymbolId token = input[i];
    StartSet();
    for (uint32_t k = scan_begin; token != kNoSymbol && k < scan_end; ++k) {
      if (dotted_next_[items_[k].dotted] == token) Add(items_[k].dotted + 1, items_[k].origin);
    }
    if (current_set_size_ == 0) {
      set_begin_.push_back(static_cast<uint32_t>(items_.size()));
      return i;
    }
  }
}

bool EarleyParser::Accepts(uint32_t i, SymbolId start) const {
  const SymbolId augmented = grammar_.augmented_start(start);
  for (const Item& item : set(i)) {
    if (item.origin == 0 && dotted_next_[item.dotted] == kNoSymbol &&
        grammar_.productions()[dotted_production_[item.dotted]].lhs == augmented) {
      return true;
    }
  }
  return false;
}

bool EarleyParser::Recognize(std::span<const SymbolId> input, SymbolId start) {
  uint32_t consumed = BuildChart(input, start, true);
  return consumed == input.size() && Accepts(consumed, start);
}

void EarleyParser::ExpectedAt(uint32_t i, std::vector<SymbolId>& out) const {
  out.clear();
  for (const Item& item : set(i)) {
    SymbolId next = dotted_next_[item.dotted];
    if (next != kNoSymbol && grammar_.is_terminal(next)) out.push_back(next);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

Suggestion EarleyParser::Suggest(std::span<const SymbolId> prefix, SymbolId start) {
  Suggestion suggestion;
  uint32_t consumed = BuildChart(prefix, start, true);
  if (consumed != prefix.size()) {
    suggestion.failed_at = consumed;
    return suggestion;
  }
  suggestion.prefix_valid = true;
  suggestion.complete = Accepts(consumed, start);
  ExpectedAt(consumed, suggestion.next);
  return suggestion;
}

Diagnostic EarleyParser::Diagnose(std::span<const SymbolId> input, SymbolId start,
                                  std::span<const std::string> names) {
  Diagnostic diagnostic;
  const uint32_t consumed = BuildChart(input, start, true);
  if (consumed == input.size() && Accepts(consumed, start)) {
    diagnostic.valid = true;
    diagnostic.message = "valid";
    return diagnostic;
  }
  diagnostic.position = consumed;
  ExpectedAt(consumed, diagnostic.expected);
  diagnostic.end_expected = Accepts(consumed, start);
  std::string expected;
  for (SymbolId s : diagnostic.expected) {
    expected += (expected.empty() ? "" : ", ") + grammar_.symbol_name(s);
  }
  if (diagnostic.end_expected) expected += expected.empty() ? "the end" : ", or the end";
  const std::string before =
      consumed == 0 ? "the start" : "'" + JoinActions(grammar_, input.first(consumed)) + "'";
  if (consumed == input.size()) {
    diagnostic.message =
        "incomplete: after " + before + " the string must go on with one of: " + expected;
    return diagnostic;
  }
  diagnostic.unknown_symbol = input[consumed] == kNoSymbol;
  const std::string position = "action " + std::to_string(consumed + 1);
  if (diagnostic.unknown_symbol) {
    const std::string name = consumed < names.size() ? " '" + names[consumed] + "'" : "";
    diagnostic.message =
        position + name + " is not a terminal of the grammar; expected one of: " + expected;
  } else {
    diagnostic.message =
        position + " '" + grammar_.symbol_name(input[consumed]) + "' cannot follow " + before +
        "; expected one of: " + (expected.empty() ? "nothing (no action may follow)" : expected);
  }
  return diagnostic;
}

}  // namespace mogra
