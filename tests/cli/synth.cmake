# CLI tests for mogra synth: usage and rejection paths (the full run is tests/synth/synthesis_test).
set(diagrams "${PROJECT_SOURCE_DIR}/examples/diagrams")
mogra_cli_test(help_synth STANDALONE CODE 0
  MATCH "Usage:.*synth.*--grammar.*--output.*--seed.*--chains.*--iterations.*--time-limit.*--from.*--weights" ARGS synth --help)
mogra_cli_test(synth_needs_output STANDALONE CODE 2 MATCH "--output is required"
  ARGS synth ${diagrams}/pass_and_shoot.json)
mogra_cli_test(synth_missing_diagram STANDALONE CODE 2 MATCH "/nonexistent.json"
  ARGS synth /nonexistent.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out)
mogra_cli_test(synth_infeasible STANDALONE CODE 1 MATCH "backward_in_time.json: infeasible: "
  ARGS synth ${diagrams}/infeasible/backward_in_time.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out
       --grammar ${PROJECT_SOURCE_DIR}/grammars/basketball.mg)
mogra_cli_test(synth_bad_grammar STANDALONE CODE 2 MATCH "undefined.mg:2:8"
  ARGS synth ${diagrams}/pass_and_shoot.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out
       --grammar ${cli_data}/grammars/undefined.mg)
mogra_cli_test(synth_no_database STANDALONE CODE 1 MATCH "no mogra database at '/nonexistent/x.mogra'"
  ARGS --db /nonexistent/x.mogra synth ${diagrams}/pass_and_shoot.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out
       --grammar ${PROJECT_SOURCE_DIR}/grammars/basketball.mg)
mogra_cli_test(synth_bad_chains STANDALONE CODE 2 MATCH "--chains" ARGS synth ${diagrams}/pass_and_shoot.json -o x --chains 0)
# --weights: a typo or a syntax error is refused before the database is opened.
mogra_cli_test(synth_weights_unknown_key STANDALONE CODE 2
  MATCH "typo.json: unknown weight 'positoin' .known: w_user, w_smooth"
  ARGS --db /nonexistent/x.mogra synth ${diagrams}/pass_and_shoot.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out
       --grammar ${PROJECT_SOURCE_DIR}/grammars/basketball.mg --weights ${cli_data}/weights/typo.json)
mogra_cli_test(synth_weights_syntax STANDALONE CODE 2
  MATCH "syntax.json: not valid JSON: .*line 2, column 11"
  ARGS --db /nonexistent/x.mogra synth ${diagrams}/pass_and_shoot.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out
       --grammar ${PROJECT_SOURCE_DIR}/grammars/basketball.mg --weights ${cli_data}/weights/syntax.json)
mogra_cli_test(synth_weights_missing STANDALONE CODE 2 MATCH "/nonexistent/w.json"
  ARGS synth ${diagrams}/pass_and_shoot.json -o ${CMAKE_CURRENT_BINARY_DIR}/synth-out
       --grammar ${PROJECT_SOURCE_DIR}/grammars/basketball.mg --weights /nonexistent/w.json)
