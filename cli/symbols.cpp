#include "cli/symbols.h"

#include <algorithm>
#include <cstdio>

#include "cli/suggest.h"
#include "grammars/mg_reader.h"

namespace mogra::cli {

bool KnownSymbols::Expected(const std::string& symbol) const {
  return std::find(terminals.begin(), terminals.end(), symbol) != terminals.end() ||
         std::find(confirmed.begin(), confirmed.end(), symbol) != confirmed.end();
}

std::vector<std::string> KnownSymbols::All() const {
  std::vector<std::string> all = terminals;
  for (const std::string& symbol : used) {
    if (std::find(all.begin(), all.end(), symbol) == all.end()) all.push_back(symbol);
  }
  return all;
}

KnownSymbols LoadKnownSymbols(ClipStore& store, const std::string& grammar_path) {
  KnownSymbols known;
  if (auto grammar = LoadGrammar(grammar_path)) {
    known.grammar = grammar_path;
    for (SymbolId s = 0; s < grammar->terminal_count(); ++s)
      known.terminals.push_back(grammar->symbol_name(s));
  }
  if (auto symbols = store.Symbols()) {
    for (const ClipStore::SymbolUse& use : *symbols) {
      known.used.push_back(use.symbol);
      if (use.confirmed) known.confirmed.push_back(use.symbol);
    }
  }
  return known;
}

void WarnUnknownSymbol(ClipStore& store, const std::string& symbol,
                       const std::string& grammar_path) {
  const KnownSymbols known = LoadKnownSymbols(store, grammar_path);
  if (known.Expected(symbol)) return;
  const std::string where = known.grammar.empty()
                                ? "the grammar (" + grammar_path + " could not be read)"
                                : known.grammar;
  const auto guess = Nearest(symbol, known.All());
  std::fprintf(
      stderr,
      "mogra: warning: '%s' is not a terminal of %s nor the symbol of any confirmed clip%s\n",
      symbol.c_str(), where.c_str(), guess ? (" (did you mean " + *guess + "?)").c_str() : "");
}

}  // namespace mogra::cli
