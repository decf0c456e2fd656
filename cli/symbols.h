// Symbols a labeller is expected to use, for typo warnings and "did you mean" notes: the
// terminals of the grammar in use and the symbols already in the database.
#pragma once

#include <string>
#include <vector>

#include "db/clips.h"

namespace mogra::cli {

struct KnownSymbols {
  std::string grammar;                 // the grammar file read ("" when it could not be read)
  std::vector<std::string> terminals;  // its terminals
  std::vector<std::string> confirmed;  // symbols of confirmed clips
  std::vector<std::string> used;       // symbols of any clip
  bool Expected(const std::string& symbol) const;  // a terminal or a confirmed clip's symbol
  std::vector<std::string> All() const;            // terminals, then database symbols
};

KnownSymbols LoadKnownSymbols(ClipStore& store, const std::string& grammar_path);

// "mogra: warning: 'walkk' is not a terminal of grammars/basketball.mg nor the symbol of any
// confirmed clip (did you mean walk?)" on stderr, when the symbol is not expected.
void WarnUnknownSymbol(ClipStore& store, const std::string& symbol,
                       const std::string& grammar_path);

}  // namespace mogra::cli
