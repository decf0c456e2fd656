// RoleChecker: is a role X̂ a subsequence of some string of L(start)?
//
// The subsequences of a context-free language form a context-free language: replace every
// terminal occurrence t by a nonterminal `opt:t -> t | ε`. The checker compiles that grammar once
// and recognises X̂ with the Earley parser. An example string comes from a bounded search over
// the original grammar with EarleyParser::Suggest: the role's symbols in order, with as few
// inserted symbols as possible (iterative deepening, at most kMaxInsertions).
#include <algorithm>

#include "grammars/earley.h"
#include "synth/diagram.h"

namespace mogra {
namespace {

constexpr uint32_t kMaxInsertions = 6;
constexpr uint32_t kMaxSuggestCalls = 20000;

std::string Join(std::span<const std::string> words, size_t count) {
  std::string text;
  for (size_t i = 0; i < count && i < words.size(); ++i) text += (i ? " " : "") + words[i];
  return text;
}

Result<Grammar> SubsequenceGrammar(const Grammar& g) {
  RawGrammar raw;
  raw.file = g.file();
  raw.name = g.name() + " (subsequences)";
  for (SymbolId s : g.starts()) {
    raw.starts.push_back(g.symbol_name(s));
    raw.start_locations.push_back({});
  }
  for (SymbolId t = 0; t < g.terminal_count(); ++t) {
    raw.declared_terminals.push_back(g.symbol_name(t));
    raw.declared_locations.push_back({});
  }
  for (uint32_t p = 0; p < g.user_production_count(); ++p) {
    RawProduction production;
    production.lhs = g.symbol_name(g.productions()[p].lhs);
    for (SymbolId s : g.rhs(p)) {
      RawSymbolRef ref;
      ref.name = g.is_terminal(s) ? "opt:" + g.symbol_name(s) : g.symbol_name(s);
      production.rhs.push_back(std::move(ref));
    }
    raw.productions.push_back(std::move(production));
  }
  for (SymbolId t = 0; t < g.terminal_count(); ++t) {
    RawProduction keep, drop;
    keep.lhs = drop.lhs = "opt:" + g.symbol_name(t);
    RawSymbolRef ref;
    ref.name = g.symbol_name(t);
    keep.rhs.push_back(ref);
    raw.productions.push_back(std::move(keep));
    raw.productions.push_back(std::move(drop));
  }
  return Grammar::Build(raw);
}

}  // namespace

struct RoleChecker::State {
  const Grammar* grammar = nullptr;
  std::unique_ptr<Grammar> subsequences;
  std::unique_ptr<EarleyParser> parser, subsequence_parser;
  uint32_t calls = 0;

  bool Search(std::vector<SymbolId>& prefix, std::span<const SymbolId> role, size_t k,
              uint32_t budget, SymbolId start) {
    if (++calls > kMaxSuggestCalls) return false;
    const Suggestion s = parser->Suggest(prefix, start);
    if (!s.prefix_valid) return false;
    if (k == role.size() && s.complete) return true;
    const bool matches =
        k < role.size() && std::binary_search(s.next.begin(), s.next.end(), role[k]);
    if (matches) {
      prefix.push_back(role[k]);
      if (Search(prefix, role, k + 1, budget, start)) return true;
      prefix.pop_back();
    }
    if (budget == 0) return false;
    for (SymbolId next : s.next) {
      if (matches && next == role[k]) continue;
      prefix.push_back(next);
      if (Search(prefix, role, k, budget - 1, start)) return true;
      prefix.pop_back();
    }
    return false;
  }
};

RoleChecker::RoleChecker() : state_(std::make_unique<State>()) {}
RoleChecker::RoleChecker(RoleChecker&&) noexcept = default;
RoleChecker& RoleChecker::operator=(RoleChecker&&) noexcept = default;
RoleChecker::~RoleChecker() = default;

Result<RoleChecker> RoleChecker::Create(const Grammar& grammar) {
  auto subsequences = SubsequenceGrammar(grammar);
  if (!subsequences.ok()) {
    return MakeError(ErrorCode::kInternal, "cannot build the subsequence grammar of '" +
                                               grammar.file() +
                                               "': " + subsequences.error().message);
  }
  RoleChecker checker;
  checker.state_->grammar = &grammar;
  checker.state_->subsequences = std::make_unique<Grammar>(std::move(subsequences.value()));
  checker.state_->parser = std::make_unique<EarleyParser>(grammar);
  checker.state_->subsequence_parser =
      std::make_unique<EarleyParser>(*checker.state_->subsequences);
  return checker;
}

RoleChecker::Check RoleChecker::Verify(std::span<const std::string> role,
                                       const std::string& start) {
  State& st = *state_;
  const Grammar& g = *st.grammar;
  Check check;
  const SymbolId start_id = g.find_symbol(start);
  if (start_id == kNoSymbol || g.augmented_start(start_id) == kNoSymbol) {
    check.message = "'" + start + "' is not a start symbol of the grammar";
    return check;
  }
  const SymbolId sub_start = st.subsequences->find_symbol(start);
  std::vector<SymbolId> ids = ActionIds(g, role);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == kNoSymbol || !g.is_terminal(ids[i])) {
      check.failed_at = static_cast<uint32_t>(i);
      check.message = "'" + role[i] + "' is not a terminal of the grammar";
      return check;
    }
  }
  // Terminal ids agree between the two grammars: the copy declares them in the same order.
  if (!st.subsequence_parser->Recognize(ids, sub_start)) {
    size_t k = 1;
    while (k < ids.size() &&
           st.subsequence_parser->Recognize(std::span<const SymbolId>(ids.data(), k), sub_start))
      ++k;
    check.failed_at = static_cast<uint32_t>(k - 1);
    check.message = k == 1 ? "no string of " + start + " contains '" + role[0] + "'"
                           : "no string of " + start + " has '" + Join(role, k) +
                                 "' as a subsequence: '" + role[k - 1] + "' cannot come after '" +
                                 Join(role, k - 1) + "'";
    return check;
  }
  check.realisable = true;
  st.calls = 0;
  std::vector<SymbolId> prefix;
  for (uint32_t budget = 0; budget <= kMaxInsertions && st.calls <= kMaxSuggestCalls; ++budget) {
    prefix.clear();
    if (st.Search(prefix, ids, 0, budget, start_id)) {
      for (SymbolId s : prefix) check.example.push_back(g.symbol_name(s));
      break;
    }
  }
  return check;
}

}  // namespace mogra
