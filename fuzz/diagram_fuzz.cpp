// Tactics diagrams: the reader, the compiler (roles, rules, ball tracing, the grammar check) and
// the drawing of the diagram's marks, on arbitrary text.
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_targets.h"
#include "grammars/mg_reader.h"
#include "synth/court_svg.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"

namespace mogra::fuzz {
namespace {

const mogra::Grammar& Basketball() {
  static const mogra::Grammar kGrammar = [] {
    auto loaded = LoadGrammar(std::string(MOGRA_SOURCE_DIR) + "/grammars/basketball.mg");
    Check(loaded.ok(), "grammars/basketball.mg loads");
    return std::move(loaded.value());
  }();
  return kGrammar;
}

}  // namespace

int Diagram(const uint8_t* data, size_t size) {
  const mogra::Grammar& grammar = Basketball();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto diagram = ParseDiagram(text, "fuzz.json");
  if (!diagram.ok()) return 0;
  CourtPlot plot;
  plot.title = diagram->name;
  plot.rim = diagram->rim;
  plot.diagram = DiagramMarks(diagram.value());
  (void)CourtSvg(plot);
  (void)CompileDiagram(diagram.value(), grammar);
  return 0;
}

}  // namespace mogra::fuzz
