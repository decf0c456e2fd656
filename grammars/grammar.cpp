#include "grammars/grammar.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <queue>
#include <unordered_map>

#include "grammars/set_propagation.h"

namespace mogra {

std::string FormatLocation(const std::string& file, SourceLocation location) {
  if (location.line == 0) return file;
  return file + ":" + std::to_string(location.line) + ":" + std::to_string(location.column);
}

Result<SymbolId> Grammar::ResolveStart(const std::string& name, const char* what) const {
  if (name.empty()) return kNoSymbol;
  const SymbolId s = find_symbol(name);
  if (s != kNoSymbol && augmented_start(s) != kNoSymbol) return s;
  std::string list;
  for (SymbolId t : starts()) list += (list.empty() ? "" : ", ") + symbol_name(t);
  return MakeError(
      ErrorCode::kInvalidInput,
      std::string(what) + " '" + name + "' is not a start symbol of the grammar (" + list + ")");
}

SymbolId Grammar::find_symbol(std::string_view name) const {
  for (SymbolId s = 0; s < user_symbol_count_; ++s) {
    if (names_[s] == name) return s;
  }
  return kNoSymbol;
}

std::span<const uint32_t> Grammar::productions_of(SymbolId nonterminal) const {
  uint32_t index = nonterminal - terminal_count_;
  return {productions_by_lhs_.data() + lhs_offsets_[index],
          lhs_offsets_[index + 1] - lhs_offsets_[index]};
}

SymbolId Grammar::augmented_start(SymbolId start) const {
  if (start == kNoSymbol) return augmented_starts_.back();
  for (size_t i = 0; i < starts_.size(); ++i) {
    if (starts_[i] == start) return augmented_starts_[i];
  }
  return kNoSymbol;
}

std::string ProductionText(const Grammar& grammar, uint32_t production) {
  const Production& p = grammar.productions()[production];
  std::string text = grammar.symbol_name(p.lhs) + " ->";
  if (p.rhs_size == 0) return text + " ε";
  for (uint32_t i = 0; i < p.rhs_size; ++i) {
    text += " " + grammar.symbol_name(grammar.rhs(p)[i]);
    const std::string& mark = grammar.mark(production, i);
    if (mark == "dagger") {
      text += "†";
    } else if (mark == "ddagger") {
      text += "‡";
    } else if (!mark.empty()) {
      text += "@" + mark;
    }
  }
  return text;
}

// Builds a Grammar from a RawGrammar in the order of the checks in Grammar::Build's contract.
class GrammarCompiler {
 public:
  explicit GrammarCompiler(const RawGrammar& raw) : raw_(raw) {}

  Result<Grammar> Run() {
    out_.file_ = raw_.file;
    out_.name_ = raw_.name;
    for (auto step : {&GrammarCompiler::CheckSize, &GrammarCompiler::AssignSymbols,
                      &GrammarCompiler::CompileProductions, &GrammarCompiler::CheckProductive,
                      &GrammarCompiler::CheckReachable, &GrammarCompiler::CompileAnnotations}) {
      if (Status status = (this->*step)(); !status.ok()) return status.error();
    }
    Augment();
    ComputeTables();
    return std::move(out_);
  }

 private:
  Error ErrorAt(SourceLocation location, const std::string& message) const {
    return MakeError(ErrorCode::kInvalidInput,
                     FormatLocation(raw_.file, location) + ": " + message);
  }

  SymbolId Id(const std::string& name) const {
    auto it = ids_.find(name);
    return it == ids_.end() ? kNoSymbol : it->second;
  }

  Status CheckSize() {
    if (raw_.productions.size() > kMaxGrammarProductions) {
      return ErrorAt(raw_.productions[kMaxGrammarProductions].location,
                     "more than " + std::to_string(kMaxGrammarProductions) +
                         " productions (alternatives): larger than mogra's grammar limit");
    }
    size_t rhs = 0;
    for (const RawProduction& p : raw_.productions) {
      rhs += p.rhs.size();
      if (rhs > kMaxGrammarRhsSymbols) {
        return ErrorAt(p.location, "more than " + std::to_string(kMaxGrammarRhsSymbols) +
                                       " symbols on right-hand sides: larger than mogra's "
                                       "grammar limit");
      }
    }
    return Status::Ok();
  }

  Status AssignSymbols() {
    if (raw_.productions.empty()) {
      return ErrorAt({}, "the grammar has no productions (expected lines like 'S -> a S | ε')");
    }
    std::vector<std::string> nonterminals;
    std::unordered_map<std::string, SourceLocation> lhs_location;
    for (const RawProduction& p : raw_.productions) {
      if (lhs_location.emplace(p.lhs, p.location).second) nonterminals.push_back(p.lhs);
    }
    std::vector<std::string> terminals;
    std::unordered_map<std::string, bool> is_terminal;
    for (size_t i = 0; i < raw_.declared_terminals.size(); ++i) {
      const std::string& name = raw_.declared_terminals[i];
      if (lhs_location.count(name)) {
        return ErrorAt(raw_.declared_locations[i],
                       "'" + name + "' is declared a terminal but has productions (line " +
                           std::to_string(lhs_location[name].line) + ")");
      }
      if (is_terminal.emplace(name, true).second) terminals.push_back(name);
    }
    const bool strict = !raw_.declared_terminals.empty();
    for (const RawProduction& p : raw_.productions) {
      for (const RawSymbolRef& ref : p.rhs) {
        if (lhs_location.count(ref.name) || is_terminal.count(ref.name)) continue;
        if (strict) {
          return ErrorAt(ref.location, "undefined symbol '" + ref.name +
                                           "': not a declared terminal and no productions");
        }
        if (std::isupper(static_cast<unsigned char>(ref.name[0]))) {
          return ErrorAt(ref.location, "undefined nonterminal '" + ref.name +
                                           "' (no production has it on the left-hand side)");
        }
        is_terminal.emplace(ref.name, true);
        terminals.push_back(ref.name);
      }
    }
    if (terminals.size() > kMaxGrammarTerminals) {
      return ErrorAt(DeclaredLocation(terminals[kMaxGrammarTerminals]),
                     "more than " + std::to_string(kMaxGrammarTerminals) +
                         " terminals: larger than mogra's grammar limit");
    }
    if (terminals.size() + nonterminals.size() > kMaxGrammarSymbols) {
      return ErrorAt(lhs_location[nonterminals[kMaxGrammarSymbols - terminals.size()]],
                     "more than " + std::to_string(kMaxGrammarSymbols) +
                         " symbols: larger than mogra's grammar limit");
    }
    out_.terminal_count_ = static_cast<uint32_t>(terminals.size());
    for (const std::string& name : terminals) AddSymbol(name);
    for (const std::string& name : nonterminals) AddSymbol(name);
    out_.user_symbol_count_ = out_.symbol_count();
    lhs_location_ = std::move(lhs_location);
    return Status::Ok();
  }

  void AddSymbol(const std::string& name) {
    ids_.emplace(name, static_cast<SymbolId>(out_.names_.size()));
    out_.names_.push_back(name);
  }

  Status CompileProductions() {
    for (const RawProduction& raw : raw_.productions) {
      Production p{Id(raw.lhs), static_cast<uint32_t>(out_.rhs_symbols_.size()),
                   static_cast<uint32_t>(raw.rhs.size()), false, raw.location};
      for (const RawSymbolRef& ref : raw.rhs) {
        SymbolId s = Id(ref.name);
        if (!ref.mark.empty() && !out_.is_terminal(s)) {
          return ErrorAt(ref.location, "marks (†, @name) apply to terminals; '" + ref.name +
                                           "' is a nonterminal");
        }
        out_.rhs_symbols_.push_back(s);
        out_.rhs_marks_.push_back(ref.mark);
      }
      out_.productions_.push_back(p);
    }
    out_.user_production_count_ = static_cast<uint32_t>(out_.productions_.size());
    if (raw_.starts.empty()) {
      out_.starts_.push_back(out_.productions_.front().lhs);
      return Status::Ok();
    }
    std::unordered_map<SymbolId, size_t> listed;  // start symbol → its first position
    for (size_t i = 0; i < raw_.starts.size(); ++i) {
      SymbolId s = Id(raw_.starts[i]);
      if (s == kNoSymbol || out_.is_terminal(s)) {
        return ErrorAt(raw_.start_locations[i],
                       "start symbol '" + raw_.starts[i] + "' has no productions");
      }
      // A repeated start symbol would add a second, identical "<any start>" production: every
      // string would parse twice and the LR(1) report would show a conflict the file never meant.
      if (const auto [it, fresh] = listed.emplace(s, i); !fresh) {
        const SourceLocation first = raw_.start_locations[it->second];
        return ErrorAt(raw_.start_locations[i], "start symbol '" + raw_.starts[i] +
                                                    "' listed twice (first at line " +
                                                    std::to_string(first.line) + ", column " +
                                                    std::to_string(first.column) + ")");
      }
      out_.starts_.push_back(s);
    }
    return Status::Ok();
  }

  // Productions (with multiplicity) in which each nonterminal occurs on the right-hand side, as a
  // CSR over nonterminals: the worklist passes below visit each occurrence once.
  struct Occurrences {
    std::vector<uint32_t> offsets, productions;
    std::span<const uint32_t> of(uint32_t nonterminal_index) const {
      return {productions.data() + offsets[nonterminal_index],
              offsets[nonterminal_index + 1] - offsets[nonterminal_index]};
    }
  };
  Occurrences FindOccurrences() const {
    const uint32_t t0 = out_.terminal_count_;
    Occurrences o;
    o.offsets.assign(out_.nonterminal_count() + 1, 0);
    for (const Production& p : out_.productions_) {
      for (SymbolId s : out_.rhs(p)) {
        if (!out_.is_terminal(s)) ++o.offsets[s - t0 + 1];
      }
    }
    for (uint32_t i = 0; i + 1 < o.offsets.size(); ++i) o.offsets[i + 1] += o.offsets[i];
    o.productions.resize(o.offsets.back());
    std::vector<uint32_t> fill(o.offsets.begin(), o.offsets.end() - 1);
    for (uint32_t q = 0; q < out_.productions_.size(); ++q) {
      for (SymbolId s : out_.rhs(out_.productions_[q])) {
        if (!out_.is_terminal(s)) o.productions[fill[s - t0]++] = q;
      }
    }
    return o;
  }

  // The least set of nonterminals closed under "some production's right-hand side is made only
  // of `counted` symbols and of members": linear (each occurrence is visited once). `counted`
  // says whether a terminal counts as already in (productive) or never (nullable).
  std::vector<uint8_t> Closure(bool terminals_in) const {
    const uint32_t t0 = out_.terminal_count_;
    const Occurrences occurrences = FindOccurrences();
    std::vector<uint8_t> in(out_.symbol_count(), 0);
    for (SymbolId t = 0; t < t0; ++t) in[t] = terminals_in;
    std::vector<uint32_t> missing(out_.productions_.size(), 0);
    std::vector<SymbolId> ready;
    for (uint32_t q = 0; q < out_.productions_.size(); ++q) {
      const Production& p = out_.productions_[q];
      for (SymbolId s : out_.rhs(p)) missing[q] += out_.is_terminal(s) ? !terminals_in : 1;
      if (missing[q] == 0) ready.push_back(p.lhs);
    }
    while (!ready.empty()) {
      const SymbolId s = ready.back();
      ready.pop_back();
      if (in[s]) continue;
      in[s] = 1;
      for (uint32_t q : occurrences.of(s - t0)) {
        if (--missing[q] == 0) ready.push_back(out_.productions_[q].lhs);
      }
    }
    return in;
  }

  Status CheckProductive() {
    const std::vector<uint8_t> productive = Closure(/*terminals_in=*/true);
    // Name the nonterminal that causes it: one whose every alternative refers to itself (S -> a B
    // is unproductive only because B -> carry B is); else the first unproductive one.
    std::vector<uint8_t> self_recursive(out_.symbol_count(), 1);
    for (const Production& p : out_.productions_) {
      auto rhs = out_.rhs(p);
      if (!productive[p.lhs] && std::find(rhs.begin(), rhs.end(), p.lhs) == rhs.end())
        self_recursive[p.lhs] = 0;
    }
    SymbolId culprit = kNoSymbol;
    for (SymbolId s = out_.terminal_count_; s < out_.symbol_count(); ++s) {
      if (productive[s]) continue;
      if (culprit == kNoSymbol || (self_recursive[s] && !self_recursive[culprit])) culprit = s;
    }
    if (culprit != kNoSymbol) {
      return ErrorAt(lhs_location_[out_.names_[culprit]],
                     "nonterminal '" + out_.names_[culprit] +
                         "' derives no terminal string (every alternative leads back to it; "
                         "add a terminating alternative such as '| ε')");
    }
    return Status::Ok();
  }

  Status CheckReachable() {
    std::vector<std::vector<uint32_t>> by_lhs(out_.nonterminal_count());
    for (uint32_t q = 0; q < out_.productions_.size(); ++q)
      by_lhs[out_.productions_[q].lhs - out_.terminal_count_].push_back(q);
    std::vector<uint8_t> reached(out_.symbol_count(), 0);
    std::vector<SymbolId> stack(out_.starts_.begin(), out_.starts_.end());
    for (SymbolId s : stack) reached[s] = 1;
    while (!stack.empty()) {
      SymbolId s = stack.back();
      stack.pop_back();
      if (out_.is_terminal(s)) continue;
      for (uint32_t q : by_lhs[s - out_.terminal_count_]) {
        for (SymbolId child : out_.rhs(out_.productions_[q])) {
          if (!reached[child]) {
            reached[child] = 1;
            stack.push_back(child);
          }
        }
      }
    }
    std::string starts;
    for (SymbolId s : out_.starts_) starts += (starts.empty() ? "" : ", ") + out_.names_[s];
    // Nonterminals first: an unreachable nonterminal makes its terminals unreachable too, and
    // naming it is the useful message.
    for (uint32_t k = 0; k < out_.symbol_count(); ++k) {
      const SymbolId s = (k + out_.terminal_count_) % out_.symbol_count();
      if (reached[s]) continue;
      SourceLocation location =
          out_.is_terminal(s) ? DeclaredLocation(out_.names_[s]) : lhs_location_[out_.names_[s]];
      return ErrorAt(location, std::string(out_.is_terminal(s) ? "terminal '" : "nonterminal '") +
                                   out_.names_[s] + "' is unreachable from the start symbol(s) " +
                                   starts);
    }
    return Status::Ok();
  }

  SourceLocation DeclaredLocation(const std::string& name) const {
    for (size_t i = 0; i < raw_.declared_terminals.size(); ++i) {
      if (raw_.declared_terminals[i] == name) return raw_.declared_locations[i];
    }
    for (const RawProduction& p : raw_.productions) {
      for (const RawSymbolRef& ref : p.rhs) {
        if (ref.name == name) return ref.location;
      }
    }
    return {};
  }

  Status CompileAnnotations() {
    out_.terminal_info_.resize(out_.terminal_count_);
    std::unordered_map<SymbolId, std::vector<std::string>> marks;  // marked occurrences
    for (size_t i = 0; i < out_.rhs_symbols_.size(); ++i) {
      if (!out_.rhs_marks_[i].empty()) AddUnique(marks[out_.rhs_symbols_[i]], out_.rhs_marks_[i]);
    }
    const auto has_marked_occurrence = [&marks](SymbolId terminal, const std::string& mark) {
      const auto it = marks.find(terminal);
      return it != marks.end() &&
             std::find(it->second.begin(), it->second.end(), mark) != it->second.end();
    };
    for (const RawAnnotation& a : raw_.annotations) {
      SymbolId s = Id(a.target.name);
      if (s == kNoSymbol) {
        return ErrorAt(a.target.location, "annotation of unknown symbol '" + a.target.name + "'");
      }
      if (!out_.is_terminal(s)) {
        return ErrorAt(a.target.location, "rules and requirements attach to terminals; '" +
                                              a.target.name + "' is a nonterminal");
      }
      if (!a.target.mark.empty() && !has_marked_occurrence(s, a.target.mark)) {
        return ErrorAt(a.target.location,
                       "no production has an occurrence of '" + a.target.name + "' with this mark");
      }
      TerminalInfo& info = out_.terminal_info_[s];
      for (const SemanticRule& rule : a.rules) {
        info.rules.push_back(rule);
        info.rule_marks.push_back(a.target.mark);
      }
      for (const std::string& e : a.required_events) AddUnique(info.required_events, e);
      for (const std::string& r : a.required_relations) AddUnique(info.required_relations, r);
    }
    return Status::Ok();
  }

  static void AddUnique(std::vector<std::string>& list, const std::string& value) {
    if (std::find(list.begin(), list.end(), value) == list.end()) list.push_back(value);
  }

  void AddAugmented(const std::string& name, std::span<const SymbolId> alternatives) {
    SymbolId lhs = static_cast<SymbolId>(out_.names_.size());
    out_.names_.push_back(name);
    out_.augmented_starts_.push_back(lhs);
    for (SymbolId s : alternatives) {
      out_.productions_.push_back(
          Production{lhs, static_cast<uint32_t>(out_.rhs_symbols_.size()), 1, true, {}});
      out_.rhs_symbols_.push_back(s);
      out_.rhs_marks_.emplace_back();
    }
  }

  void Augment() {
    for (SymbolId s : out_.starts_) AddAugmented("<start:" + out_.names_[s] + ">", {&s, 1});
    AddAugmented("<any start>", out_.starts_);
    // CSR of productions by left-hand side.
    uint32_t nonterminals = out_.nonterminal_count();
    out_.lhs_offsets_.assign(nonterminals + 1, 0);
    for (const Production& p : out_.productions_)
      ++out_.lhs_offsets_[p.lhs - out_.terminal_count_ + 1];
    for (uint32_t i = 0; i < nonterminals; ++i) out_.lhs_offsets_[i + 1] += out_.lhs_offsets_[i];
    out_.productions_by_lhs_.resize(out_.productions_.size());
    std::vector<uint32_t> fill(out_.lhs_offsets_.begin(), out_.lhs_offsets_.end() - 1);
    for (uint32_t i = 0; i < out_.productions_.size(); ++i) {
      out_.productions_by_lhs_[fill[out_.productions_[i].lhs - out_.terminal_count_]++] = i;
    }
  }

  void ComputeTables() {
    out_.nullable_ = Closure(/*terminals_in=*/false);
    ComputeFirst();
    ComputeMinLength();
  }

  // FIRST sets as bits: FIRST(A) ⊇ FIRST(X) for every X in the nullable prefix of A's
  // right-hand sides, each terminal seeded with itself (set_propagation.h).
  void ComputeFirst() {
    const uint32_t n = out_.symbol_count(), t0 = out_.terminal_count_;
    const uint32_t words = out_.first_words_ = (t0 + 63) / 64;
    out_.first_.assign(static_cast<size_t>(n) * words, 0);
    for (SymbolId s = 0; s < t0; ++s)
      out_.first_[static_cast<size_t>(s) * words + s / 64] |= uint64_t{1} << (s % 64);
    std::vector<uint32_t> offsets(n + 1, 0), targets;
    for (const Production& p : out_.productions_) {
      for (SymbolId s : out_.rhs(p)) {
        ++offsets[p.lhs + 1];
        if (!out_.nullable_[s]) break;
      }
    }
    for (uint32_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
    targets.resize(offsets.back());
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (const Production& p : out_.productions_) {
      for (SymbolId s : out_.rhs(p)) {
        targets[fill[p.lhs]++] = s;
        if (!out_.nullable_[s]) break;
      }
    }
    PropagateSets(offsets, targets, words, out_.first_);
  }

  // Shortest derivable string per symbol (Knuth's generalisation of Dijkstra's algorithm to
  // grammars): a production is ready once all its right-hand-side symbols are final, and the
  // shortest ready length is final. Lengths saturate below UINT32_MAX.
  void ComputeMinLength() {
    constexpr uint64_t kCap = std::numeric_limits<uint32_t>::max() - 1;
    const uint32_t t0 = out_.terminal_count_;
    const Occurrences occurrences = FindOccurrences();
    out_.min_length_.assign(out_.symbol_count(), std::numeric_limits<uint32_t>::max());
    std::vector<uint64_t> length(out_.productions_.size(), 0);
    std::vector<uint32_t> missing(out_.productions_.size(), 0);
    using Ready = std::pair<uint64_t, SymbolId>;
    std::priority_queue<Ready, std::vector<Ready>, std::greater<>> ready;
    for (uint32_t q = 0; q < out_.productions_.size(); ++q) {
      const Production& p = out_.productions_[q];
      for (SymbolId s : out_.rhs(p)) {
        if (out_.is_terminal(s)) {
          ++length[q];
        } else {
          ++missing[q];
        }
      }
      if (missing[q] == 0) ready.emplace(std::min(length[q], kCap), p.lhs);
    }
    for (SymbolId s = 0; s < t0; ++s) out_.min_length_[s] = 1;
    while (!ready.empty()) {
      const auto [best, s] = ready.top();
      ready.pop();
      if (out_.min_length_[s] != std::numeric_limits<uint32_t>::max()) continue;
      out_.min_length_[s] = static_cast<uint32_t>(best);
      for (uint32_t q : occurrences.of(s - t0)) {
        length[q] = std::min(length[q] + best, kCap);
        if (--missing[q] == 0) ready.emplace(length[q], out_.productions_[q].lhs);
      }
    }
  }

  const RawGrammar& raw_;
  Grammar out_;
  std::unordered_map<std::string, SymbolId> ids_;
  std::unordered_map<std::string, SourceLocation> lhs_location_;
};

Result<Grammar> Grammar::Build(const RawGrammar& raw) {
  return GrammarCompiler(raw).Run();
}

}  // namespace mogra
