# grammars: the motion-grammar engine (issue 4) — .mg reader, Earley parser, determinism
# analysis, random derivation — and the shipped grammar files (*.mg).
add_library(mogra_grammars
  grammar.cpp
  mg_reader.cpp
  semantic_rules.cpp
  earley.cpp
  parse_tree.cpp
  determinism.cpp
  set_propagation.cpp
  derivation.cpp
  take_validation.cpp
)
target_link_libraries(mogra_grammars PUBLIC mogra_core)
