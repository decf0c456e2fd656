# tests for the grammar engine: the .mg reader and its errors, the Earley parser against a
# brute-force recogniser, diagnostics and suggestions on the paper's examples, determinism,
# random derivation.
mogra_test(grammar_reader_test SOURCES reader_test.cpp LIBS mogra_grammars)
mogra_test(grammar_parser_test SOURCES parser_test.cpp brute_force.cpp LIBS mogra_grammars)
mogra_test(grammar_derivation_test SOURCES derivation_test.cpp brute_force.cpp LIBS mogra_grammars)
mogra_test(grammar_analysis_test SOURCES analysis_test.cpp brute_force.cpp LIBS mogra_grammars)
foreach(target grammar_reader_test grammar_parser_test grammar_derivation_test)
  target_compile_definitions(${target} PRIVATE MOGRA_GRAMMARS_DIR="${PROJECT_SOURCE_DIR}/grammars")
endforeach()
