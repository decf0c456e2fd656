# CLI tests for the grammar commands: grammar check, validate (strings and takes), suggest.
set(grammars "${PROJECT_SOURCE_DIR}/grammars")
set(bad_grammars "${cli_data}/grammars")

mogra_cli_test(help_grammar STANDALONE CODE 0 MATCH "Usage:.*grammar.*check" ARGS grammar --help)
mogra_cli_test(help_validate STANDALONE CODE 0 MATCH "Usage:.*validate.*--grammar.*--start.*--all.*--tree.*--json" ARGS validate --help)
mogra_cli_test(help_suggest STANDALONE CODE 0 MATCH "Usage:.*suggest.*--grammar" ARGS suggest --help)

mogra_cli_test(grammar_check_basketball STANDALONE CODE 0
  MATCH "17 terminals, 19 nonterminals, 43 productions. start symbols: SA SD.*LL\\(1\\): no, 7 conflict.*'Moves -> Move' and 'Moves -> Move Moves' both start with run, walk, idle, screen.*LR\\(1\\) from SA: yes.*LR\\(1\\) from SD: yes.*LR\\(1\\) from any start: no.*reduce/reduce on run, walk, end of input: 'Move -> run' and 'Defense -> run†'.*problems: none"
  ARGS grammar check ${grammars}/basketball.mg)
mogra_cli_test(grammar_check_carry STANDALONE CODE 0
  MATCH "4 terminals, 4 nonterminals, 7 productions.*LR\\(1\\) from S: no.*shift/reduce on walk: 'W -> walk W' and 'W -> ε'"
  ARGS grammar check ${grammars}/carry.mg)
mogra_cli_test(grammar_check_json STANDALONE CODE 0 MATCH "\"lr1\": true.*\"start\": \"SA\".*\"nonterminals\": 19"
  ARGS grammar check --json ${grammars}/basketball.mg)
mogra_cli_test(grammar_check_missing STANDALONE CODE 2 MATCH "cannot open '/nonexistent.mg'" ARGS grammar check /nonexistent.mg)
mogra_cli_test(grammar_check_undefined STANDALONE CODE 2
  MATCH "undefined.mg:2:8: undefined nonterminal 'Missing'" ARGS grammar check ${bad_grammars}/undefined.mg)
mogra_cli_test(grammar_check_unreachable STANDALONE CODE 2
  MATCH "unreachable.mg:3:1: nonterminal 'T' is unreachable from the start symbol\\(s\\) S" ARGS grammar check ${bad_grammars}/unreachable.mg)
mogra_cli_test(grammar_check_unproductive STANDALONE CODE 2
  MATCH "unproductive.mg:4:1: nonterminal 'B' derives no terminal string" ARGS grammar check ${bad_grammars}/unproductive.mg)
mogra_cli_test(grammar_check_arity STANDALONE CODE 2
  MATCH "arity.mg:3:12: synch takes 3 argument\\(s\\): synch\\(target, event or {events}, time offset\\), found 2"
  ARGS grammar check ${bad_grammars}/arity.mg)
mogra_cli_test(grammar_check_unit STANDALONE CODE 2
  MATCH "unit.mg:3:23: expected a distance \\(m, cm or mm\\), found the time '2.5 s'" ARGS grammar check ${bad_grammars}/unit.mg)

set(bb ${grammars}/basketball.mg)
mogra_cli_test(validate_paper_example STANDALONE CODE 0 MATCH "^valid" ARGS validate --grammar ${bb} --start SA catch dribble dribble shoot)
mogra_cli_test(validate_quoted_string STANDALONE CODE 0 MATCH "^valid" ARGS validate --grammar ${bb} "catch, dribble, shoot")
mogra_cli_test(validate_double_dribble STANDALONE CODE 1
  MATCH "invalid: action 3 'hold' cannot follow 'catch dribble'. expected one of: pass, pivot_left, pivot_right, dribble, layup, shoot.*catch dribble hold dribble.*\\^\\^\\^\\^"
  ARGS validate --grammar ${bb} --start SA catch dribble hold dribble)
mogra_cli_test(validate_tree STANDALONE CODE 0
  MATCH "valid \\(1 parse tree\\).SA -> Attacks.*Ball -> Catch Pivot Dribble.*Dribbles -> dribble Dribbles.*shoot  .4."
  ARGS validate --grammar ${bb} --tree catch dribble dribble shoot)
mogra_cli_test(validate_json STANDALONE CODE 1
  MATCH "\"end_expected\": false.*\"expected\": .*\"pass\",.*\"position\": 2.*\"valid\": false"
  ARGS validate --grammar ${bb} --json catch dribble hold dribble)
mogra_cli_test(validate_unknown_action STANDALONE CODE 1 MATCH "action 2 'moonwalk' is not a terminal of the grammar"
  ARGS validate --grammar ${bb} catch moonwalk)
mogra_cli_test(validate_incomplete STANDALONE CODE 1 MATCH "incomplete: after 'catch dribble' the string must go on with one of"
  ARGS validate --grammar ${bb} --start SA catch dribble)
mogra_cli_test(validate_bad_start STANDALONE CODE 2 MATCH "--start 'Moves' is not a start symbol of the grammar \\(SA, SD\\)"
  ARGS validate --grammar ${bb} --start Moves run)
mogra_cli_test(validate_bad_grammar STANDALONE CODE 2 MATCH "undefined.mg:2:8" ARGS validate --grammar ${bad_grammars}/undefined.mg a)
mogra_cli_test(validate_needs_grammar STANDALONE CODE 2 MATCH "mogra: error: --grammar is required \\(mogra validate --help\\)" ARGS validate run)
mogra_cli_test(suggest_after_dribble STANDALONE CODE 0 MATCH "next: pass pivot_left pivot_right dribble layup shoot.complete: no"
  ARGS suggest --grammar ${bb} --start SA catch dribble)
mogra_cli_test(suggest_complete STANDALONE CODE 0 MATCH "next: \\(none\\).complete: yes" ARGS suggest --grammar ${bb} --start SA walk catch shoot)
mogra_cli_test(suggest_empty STANDALONE CODE 0 MATCH "next: .*guard.*complete: yes" ARGS suggest --grammar ${bb})
mogra_cli_test(suggest_json STANDALONE CODE 0 MATCH "\"complete\": false.*\"next\": .*\"idle\"" ARGS suggest --grammar ${bb} --json catch pass)
mogra_cli_test(suggest_bad_prefix STANDALONE CODE 1 MATCH "invalid prefix: action 2 'hold' cannot follow 'hold'" ARGS suggest --grammar ${bb} hold hold)

# Takes: the confirmed clips of a take, in time order, and the grammar's clip requirements.
set(grammar_db "${CMAKE_CURRENT_BINARY_DIR}/grammar.mogra")
function(mogra_grammar_step name)
  mogra_cli_step(grammar_db ${name} FIXTURE cli_grammar_db DB ${grammar_db} ${ARGN})
endfunction()
add_test(NAME cli_grammar_db_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${grammar_db})
set_tests_properties(cli_grammar_db_setup PROPERTIES FIXTURES_SETUP cli_grammar_db LABELS "unit;cli")
mogra_grammar_step(init CODE 0 MATCH "created" ARGS init ${grammar_db})
mogra_grammar_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/tiny.bvh)
mogra_grammar_step(none_confirmed CODE 0 MATCH "take:1 tiny: no confirmed clips.*0 take\\(s\\) valid, 0 invalid, 1 without confirmed clips"
  ARGS validate --grammar ${bb} take:1)
mogra_grammar_step(add_catch CODE 0 MATCH "added clip:1" ARGS clip add take:1 0 1 catch)
mogra_grammar_step(add_dribble CODE 0 MATCH "added clip:2" ARGS clip add take:1 1 2 dribble)
mogra_grammar_step(add_shoot CODE 0 MATCH "added clip:3" ARGS clip add take:1 2 3 shoot)
mogra_grammar_step(confirm CODE 0 MATCH "confirmed 3" ARGS confirm clip:1 clip:2 clip:3)
mogra_grammar_step(missing_events CODE 1
  MATCH "take:1 tiny: INVALID, 3 clip\\(s\\): clip:1 \\(frames .0, 1\\)\\) 'catch': no 'catch' event.*clip:3 \\(frames .2, 3\\)\\) 'shoot': no 'release' event.*0 take\\(s\\) valid, 1 invalid"
  ARGS validate --grammar ${bb} --all)
# Issue 22 item 15: suggest takes take:<id> like validate: the next actions after its confirmed clips.
mogra_grammar_step(suggest_take CODE 0 MATCH "take:1 tiny: catch dribble shoot.*next: .*complete: yes"
  ARGS suggest --grammar ${bb} take:1)
mogra_grammar_step(suggest_take_and_actions CODE 2 MATCH "give actions or one take:<id>, not both"
  ARGS suggest --grammar ${bb} take:1 dribble)
mogra_grammar_step(event_catch CODE 0 MATCH "added event" ARGS event add take:1 0 catch)
mogra_grammar_step(event_release CODE 0 MATCH "added event" ARGS event add take:1 2 release)
mogra_grammar_step(valid CODE 0 MATCH "take:1 tiny: valid, 3 clip\\(s\\).*1 take\\(s\\) valid, 0 invalid" ARGS validate --grammar ${bb} --all)
mogra_grammar_step(relabel CODE 0 MATCH "labelled clip:2" ARGS label clip:2 hold --confirm)
mogra_grammar_step(violation CODE 1
  MATCH "take:1 tiny: INVALID, 3 clip\\(s\\): clip:2 \\(frames .1, 2\\)\\) 'hold': action 2 'hold' cannot follow 'catch'. expected one of: pass, pivot_left, pivot_right, dribble, layup, shoot"
  ARGS validate --grammar ${bb} take:1)
mogra_grammar_step(violation_json CODE 1 MATCH "\"violation\": {.*\"clip\": \"clip:2\",.*\"first\": 1,.*\"position\": 1"
  ARGS validate --grammar ${bb} --all --json)
mogra_grammar_step(tree_on_takes CODE 2 MATCH "--tree applies to an action string" ARGS validate --grammar ${bb} --all --tree)
mogra_grammar_step(bad_take CODE 1 MATCH "take:99" ARGS validate --grammar ${bb} take:99)
