// The .mg reader, the grammar build and everything `mogra grammar check`, `validate` and
// `suggest` run on a grammar, on arbitrary text.
#include <random>
#include <string>

#include "fuzz/fuzz_targets.h"
#include "grammars/derivation.h"
#include "grammars/determinism.h"
#include "grammars/earley.h"
#include "grammars/mg_reader.h"

namespace mogra::fuzz {

int Grammar(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto raw = ParseGrammar(text, "fuzz.mg");
  if (!raw.ok()) return 0;
  auto built = mogra::Grammar::Build(raw.value());
  if (!built.ok()) return 0;
  const mogra::Grammar& g = built.value();
  // Small limits keep one input fast; the full limits are what `grammar check` uses.
  DeterminismLimits limits;
  limits.max_states = 2000;
  limits.max_items = 200000;
  (void)AnalyzeDeterminism(g, limits);
  // Every string the grammar derives is recognised from its start symbol, and its prefixes are
  // suggested to go on with its next symbol.
  EarleyParser parser(g);
  RandomDeriver deriver(g, 12);
  std::mt19937_64 rng(size);
  for (SymbolId start : g.starts()) {
    auto tree = deriver.Derive(start, LengthBounds{0, 12}, rng);
    if (!tree.ok()) continue;
    const std::vector<SymbolId> leaves = tree->Leaves();
    Check(parser.Recognize(leaves, start), "a derived string is recognised");
    if (!leaves.empty()) {
      const Suggestion next = parser.Suggest(std::span(leaves).first(leaves.size() - 1), start);
      bool listed = false;
      for (SymbolId s : next.next) listed |= s == leaves.back();
      Check(listed, "the next symbol of a derived string is suggested");
    }
    (void)parser.Diagnose(leaves, start);
  }
  return 0;
}

}  // namespace mogra::fuzz
