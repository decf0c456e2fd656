// Earley recogniser for motion grammars: validation, diagnostics and next-action suggestion.
//
// Handles every context-free grammar: ε-productions (Aycock & Horspool's nullable rule, with the
// prediction closure of each nonterminal precomputed), left recursion, and ambiguity. Right
// recursion ("Moves -> Move Moves", "Dribbles -> dribble Dribbles") would make plain Earley
// quadratic in the string length; Leo's (1991) deterministic-reduction memo keeps it linear for
// every LR(k) grammar, so a take of thousands of clips validates in linear time.
//
// The parser owns reusable buffers: construct one per thread and call it many times; after the
// first calls it does not allocate. Parse trees and tree counts come from parse_tree.h, which
// uses the same chart without the Leo shortcut (trees need every completed item).
//
// Positions are 0-based indices into the action string; messages show them 1-based.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "grammars/grammar.h"

namespace mogra {

// Looks up each action name; unknown names become kNoSymbol (they fail at their position).
std::vector<SymbolId> ActionIds(const Grammar& grammar, std::span<const std::string> actions);

struct Diagnostic {
  bool valid = false;
  // Valid: unused. Invalid: the first position (0-based) where no continuation exists; equal to
  // the string's length when the string is a proper prefix of a valid one ("incomplete").
  uint32_t position = 0;
  bool unknown_symbol = false;     // the action at `position` is not a terminal of the grammar
  std::vector<SymbolId> expected;  // terminals valid at `position`, ascending id
  bool end_expected = false;       // the string could also have ended at `position`
  std::string message;             // one line, for people
};

struct Suggestion {
  bool prefix_valid = false;   // some valid string starts with the prefix
  uint32_t failed_at = 0;      // !prefix_valid: the first failing position
  bool complete = false;       // the prefix is itself a valid string
  std::vector<SymbolId> next;  // valid next terminals, ascending id
};

class EarleyParser {
 public:
  // `grammar` must outlive the parser.
  explicit EarleyParser(const Grammar& grammar);

  // Whether `input` derives from `start` (kNoSymbol: any of the grammar's start symbols).
  bool Recognize(std::span<const SymbolId> input, SymbolId start = kNoSymbol);

  // Recognize, and on failure explain where and why. `names`, when given, are the actions as
  // written (parallel to `input`), so that an unknown one can be named in the message.
  Diagnostic Diagnose(std::span<const SymbolId> input, SymbolId start = kNoSymbol,
                      std::span<const std::string> names = {});

  // The actions that may follow `prefix`.
  Suggestion Suggest(std::span<const SymbolId> prefix, SymbolId start = kNoSymbol);

  // --- the chart, for parse_tree.h (valid after a call with leo = false) ---
  struct Item {
    uint32_t dotted;  // see dotted_* below
    uint32_t origin;  // the set where the item's production started
  };
  // Parses the longest possible prefix; returns how many symbols were consumed before a set
  // came out empty (input.size() when the whole input was consumed).
  uint32_t BuildChart(std::span<const SymbolId> input, SymbolId start, bool leo);
  uint32_t set_count() const { return static_cast<uint32_t>(set_begin_.size()) - 1; }
  std::span<const Item> set(uint32_t i) const {
    return {items_.data() + set_begin_[i], set_begin_[i + 1] - set_begin_[i]};
  }
  // Dotted rules: production p with the dot before symbol d is id dotted_base(p) + d.
  uint32_t dotted_base(uint32_t production) const { return dotted_base_[production]; }
  uint32_t dotted_production(uint32_t dotted) const { return dotted_production_[dotted]; }
  uint32_t dotted_position(uint32_t dotted) const {
    return dotted - dotted_base_[dotted_production_[dotted]];
  }
  SymbolId dotted_next(uint32_t dotted) const { return dotted_next_[dotted]; }
  // Whether set `i` holds a completed augmented start item for `start` with origin 0.
  bool Accepts(uint32_t i, SymbolId start) const;

  const Grammar& grammar() const { return grammar_; }

 private:
  struct LeoEntry {
    SymbolId symbol;
    uint32_t dotted, origin;  // the topmost item; dotted == kNone: no deterministic reduction
  };
  struct Waiting {
    SymbolId symbol;
    uint32_t begin, end;  // into waiting_items_
  };

  void PrecomputeClosures();
  void StartSet();
  void Add(uint32_t dotted, uint32_t origin);
  void ProcessSet(uint32_t i, bool leo);
  void Complete(SymbolId lhs, uint32_t origin, bool leo);
  void IndexWaiting(uint32_t i);
  std::span<const uint32_t> WaitingFor(uint32_t set, SymbolId symbol) const;
  LeoEntry LeoFor(uint32_t set, SymbolId symbol, uint32_t depth);
  void IndexLeo(uint32_t i);
  void ExpectedAt(uint32_t i, std::vector<SymbolId>& out) const;

  const Grammar& grammar_;
  std::vector<uint32_t> dotted_base_, dotted_production_;
  std::vector<SymbolId> dotted_next_;
  // Per nonterminal: the dotted rules (origin = current set) its prediction adds, closed under
  // prediction and the nullable rule.
  std::vector<uint32_t> closure_begin_, closure_items_;
  std::vector<uint8_t> closure_predicts_;  // per nonterminal × nonterminal: predicted inside

  std::vector<Item> items_;
  std::vector<uint32_t> set_begin_;
  std::vector<uint32_t> waiting_items_;  // item indices, grouped by set, then by next symbol
  std::vector<Waiting> waiting_;
  std::vector<uint32_t> waiting_begin_;  // per set, into waiting_
  std::vector<LeoEntry> leo_;
  std::vector<uint32_t> leo_begin_;  // per set, into leo_
  std::vector<uint8_t> predicted_;   // current set: nonterminal already predicted
  // Open-addressing set of (dotted, origin) in the current set, cleared by generation.
  std::vector<uint64_t> seen_keys_;
  std::vector<uint32_t> seen_generation_;
  uint32_t generation_ = 0;
  uint32_t current_set_size_ = 0;
  std::vector<uint32_t> scratch_;
};

// Action names joined by spaces; kNoSymbol prints as "?".
std::string JoinActions(const Grammar& grammar, std::span<const SymbolId> symbols);

}  // namespace mogra
