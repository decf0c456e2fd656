// Motion grammars (paper §1, §7, §8): a context-free grammar over action symbols, with semantic
// rules and clip requirements attached to terminals.
//
// Life cycle (ozz-animation style):
//   RawGrammar   editable: symbols by name, productions, rules, with their source locations.
//                ReadGrammarFile / ParseGrammar (mg_reader.h) fill one from a `.mg` file.
//   Grammar::Build(raw)   validates (undefined, unreachable and unproductive symbols, rule
//                targets) and compiles an immutable Grammar: dense symbol ids, flattened
//                right-hand sides, nullable and FIRST sets, and augmented start productions that
//                the parsers (earley.h), the analyses (determinism.h) and the random derivation
//                (derivation.h) share.
//
// Symbol ids: terminals are 0 .. terminal_count()-1, nonterminals follow. Every id is a dense
// index into per-symbol tables. A Grammar owns all its data and is safe to share read-only
// between threads.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "grammars/semantic_rules.h"

namespace mogra {

struct SourceLocation {
  uint32_t line = 0, column = 0;  // 1-based; 0 = not from a file
};

// One symbol on a right-hand side. `mark` names a marked occurrence ("run†" has mark
// "dagger", "run@defense" has mark "defense"); rules on a marked occurrence apply only there.
struct RawSymbolRef {
  std::string name;
  std::string mark;
  SourceLocation location;
};

struct RawProduction {
  std::string lhs;
  std::vector<RawSymbolRef> rhs;  // empty = ε
  SourceLocation location;
};

// Rules, event and relation requirements for a terminal or for one marked occurrence of it.
struct RawAnnotation {
  RawSymbolRef target;
  std::vector<SemanticRule> rules;
  std::vector<std::string> required_events;     // clips of the terminal must carry these events
  std::vector<std::string> required_relations;  // …and take part in relations of these kinds
};

struct RawGrammar {
  std::string file;  // for messages; "<input>" when parsed from memory
  std::string name;
  std::vector<std::string> starts;
  std::vector<SourceLocation> start_locations;
  // Declared terminals. When the file declares any, every right-hand-side symbol must be a
  // declared terminal or have productions; otherwise a capitalised symbol without productions is
  // an undefined nonterminal and any other one is a terminal.
  std::vector<std::string> declared_terminals;
  std::vector<SourceLocation> declared_locations;
  std::vector<RawProduction> productions;
  std::vector<RawAnnotation> annotations;
};

// Size limits. Build refuses a larger grammar with the line of the first symbol or production
// past the limit. They bound every analysis of any file (the FIRST table is at most
// kMaxGrammarSymbols × kMaxGrammarTerminals bits, 32 MB); a motion grammar's terminals are the
// action kinds of a clip library, a few dozen (basketball.mg: 17 terminals, 43 productions).
inline constexpr uint32_t kMaxGrammarTerminals = 8192;
inline constexpr uint32_t kMaxGrammarSymbols = 32768;       // terminals and nonterminals
inline constexpr uint32_t kMaxGrammarProductions = 262144;  // alternatives, over all
inline constexpr uint32_t kMaxGrammarRhsSymbols = 1048576;  // right-hand-side symbols, over all

using SymbolId = uint32_t;
inline constexpr SymbolId kNoSymbol = 0xffffffffu;

struct Production {
  SymbolId lhs = kNoSymbol;
  uint32_t rhs_begin = 0, rhs_size = 0;  // into Grammar::rhs_symbols()
  bool augmented = false;                // a start production added by Build (not in the file)
  SourceLocation location;
};

// Requirements and rules of one terminal, merged from its annotations. Rules of a marked
// occurrence carry that mark; they apply only where the parse tree used that occurrence.
struct TerminalInfo {
  std::vector<SemanticRule> rules;
  std::vector<std::string> rule_marks;  // parallel to rules; "" = every occurrence
  std::vector<std::string> required_events;
  std::vector<std::string> required_relations;
};

class Grammar {
 public:
  // Validates `raw` and compiles it. Errors name the file, line and column of the offending
  // symbol: undefined nonterminal, unreachable symbol, nonterminal that derives no terminal
  // string, annotation of an unknown symbol or mark, no start symbol.
  static Result<Grammar> Build(const RawGrammar& raw);

  const std::string& file() const { return file_; }
  const std::string& name() const { return name_; }

  uint32_t symbol_count() const { return static_cast<uint32_t>(names_.size()); }
  uint32_t terminal_count() const { return terminal_count_; }
  uint32_t nonterminal_count() const { return symbol_count() - terminal_count_; }
  bool is_terminal(SymbolId s) const { return s < terminal_count_; }
  const std::string& symbol_name(SymbolId s) const { return names_[s]; }
  // kNoSymbol when the grammar has no symbol of that name.
  SymbolId find_symbol(std::string_view name) const;
  // Augmented start symbols are named "<start:SA>" and "<any start>"; they are nonterminals
  // with ids after the file's own, and never appear on a file production's right-hand side.
  uint32_t user_symbol_count() const { return user_symbol_count_; }

  // File productions first (in file order), then the augmented ones.
  std::span<const Production> productions() const { return productions_; }
  uint32_t user_production_count() const { return user_production_count_; }
  std::span<const SymbolId> rhs(const Production& p) const {
    return {rhs_symbols_.data() + p.rhs_begin, p.rhs_size};
  }
  std::span<const SymbolId> rhs(uint32_t production) const { return rhs(productions_[production]); }
  // The mark of right-hand-side symbol `index` of `production` ("" when unmarked).
  const std::string& mark(uint32_t production, uint32_t index) const {
    return rhs_marks_[productions_[production].rhs_begin + index];
  }
  // Productions of a nonterminal, as indices into productions().
  std::span<const uint32_t> productions_of(SymbolId nonterminal) const;

  std::span<const SymbolId> starts() const { return starts_; }
  // The augmented symbol S' with the single production S' -> start (or, for kNoSymbol, one
  // production per start symbol: "any start").
  SymbolId augmented_start(SymbolId start) const;
  // The start symbol named `name` ("": kNoSymbol, any start symbol); kInvalidInput naming the
  // grammar's start symbols when `name` is not one. `what` names the argument in the message
  // ("--start" for the CLI, "start" for Python).
  Result<SymbolId> ResolveStart(const std::string& name, const char* what = "start") const;

  bool nullable(SymbolId s) const { return nullable_[s] != 0; }
  // FIRST(s) as a bit set over terminals: terminal t is bit t % 64 of word t / 64.
  std::span<const uint64_t> first_set(SymbolId s) const {
    return {first_.data() + static_cast<size_t>(s) * first_words_, first_words_};
  }
  bool first_contains(SymbolId s, SymbolId terminal) const {
    return (first_set(s)[terminal / 64] >> (terminal % 64)) & 1u;
  }
  // Shortest terminal string a symbol derives; UINT32_MAX never happens after Build.
  uint32_t min_length(SymbolId s) const { return min_length_[s]; }

  const TerminalInfo& terminal_info(SymbolId terminal) const { return terminal_info_[terminal]; }

 private:
  std::string file_, name_;
  std::vector<std::string> names_;
  uint32_t terminal_count_ = 0, user_symbol_count_ = 0, user_production_count_ = 0;
  std::vector<Production> productions_;
  std::vector<SymbolId> rhs_symbols_;
  std::vector<std::string> rhs_marks_;
  std::vector<uint32_t> productions_by_lhs_, lhs_offsets_;  // CSR over nonterminals
  std::vector<SymbolId> starts_, augmented_starts_;         // augmented_starts_.back() = any
  std::vector<uint8_t> nullable_;
  std::vector<uint64_t> first_;  // symbol_count() rows of first_words_ words
  uint32_t first_words_ = 0;
  std::vector<uint32_t> min_length_;
  std::vector<TerminalInfo> terminal_info_;

  friend class GrammarCompiler;
};

// "file:line:column" (or "file" when the location is unknown).
std::string FormatLocation(const std::string& file, SourceLocation location);

// A production as text: "Attacks -> Ball pass Moves Attacks" ("ε" for an empty right side).
std::string ProductionText(const Grammar& grammar, uint32_t production);

}  // namespace mogra
