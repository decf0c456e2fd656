# CLI tests for `mogra diagram check`: the paper's seven diagrams, every infeasible example's
# reason (exit 1), and usage, unreadable or malformed files (exit 2). Regexes use '.' for ';' and
# '[' (CMake splits on ';' and treats an unbalanced '[' as a bracket argument).
set(diagrams "${PROJECT_SOURCE_DIR}/examples/diagrams")
set(bb "${PROJECT_SOURCE_DIR}/grammars/basketball.mg")

mogra_cli_test(help_diagram STANDALONE CODE 0 MATCH "Usage:.*diagram.*check" ARGS diagram --help)
mogra_cli_test(help_diagram_check STANDALONE CODE 0 MATCH "Usage:.*check.*--grammar.*--json"
  ARGS diagram check --help)

# name | expected output (after "feasible")
set(shipped
  "pass_and_shoot|4 players, 4 elements. the ball starts with A1.*A1  offense.*has the ball.*role \\(SA\\): hold pass.*role \\(SA\\): run catch shoot.*D1  defense.*marks A1.*role \\(SD\\): guard.*role \\(SD\\): guard run block.*synchs:.*A1 pass.1. release → A2 catch.1. catch: ball flight time.*A2 shoot.2. release → D2 block.2. start: 0.00 s"
  "screen|5 players.*role \\(SA\\): hold pass.*role \\(SA\\): run catch shoot.*role \\(SA\\): run screen.*role \\(SD\\): guard push.*A3 screen.1. end → D2 push.1. start: 0.00 s"
  "backdoor|4 players.*role \\(SA\\): feint run catch layup.*feint.0.: pos \\(5.00, 5.20\\) at the end.*layup.3.: dir rim"
  "give_and_go|6 players.*role \\(SA\\): hold pass run catch layup.*role \\(SA\\): catch pass.*role \\(SA\\): idle.*A2 pass.1. release → A1 catch.3. catch"
  "double_team|4 players.*role \\(SA\\): hold dribble pass.*dribble.1.: pos \\(5.80, 2.50\\) at the end.*role \\(SA\\): catch shoot"
  "passing_drills|3 players, 7 elements.*role \\(SA\\): hold pass run catch pass.*role \\(SA\\): catch pass run catch shoot.*role \\(SA\\): catch pass"
  "weave_pass|3 players.*role \\(SA\\): hold pass run catch dribble layup.*role \\(SA\\): catch dribble pass run.*role \\(SA\\): run catch dribble pass")
foreach(entry IN LISTS shipped)
  string(FIND "${entry}" "|" bar)
  string(SUBSTRING "${entry}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${entry}" ${rest} -1 expected)
  mogra_cli_test(diagram_${name} STANDALONE CODE 0 MATCH "${name}.json.: feasible.*${expected}"
    ARGS diagram check --grammar ${bb} ${diagrams}/${name}.json)
endforeach()
mogra_cli_test(diagram_json STANDALONE CODE 0
  MATCH "\"feasible\": true.*\"ball_holder\": \"A1\".*\"id\": \"A2\".*\"role\": .*\"catch\",.*\"synchs\": .*\"event_a\": \"release\".*\"flight_time\": true"
  ARGS diagram check --json --grammar ${bb} ${diagrams}/give_and_go.json)

# name | the reason, as printed after "infeasible: "
set(infeasible
  "two_ball_holders|element 1 .pass A1 → A2.: A1 passes in step 1, and so does A3 at element 2 .pass A3 → A2.: the diagram implies two ball holders"
  "two_ball_holders_stated|two ball holders: A2 starts with the ball ..ball.: true., but the ball traced backward from element 2 .shoot A2. starts with A1"
  "pass_to_self|element 1 .pass A1 → A1.: a pass to oneself: A1 passes to A1"
  "backward_in_time|element 1 .pass A2 → A3.: A2 passes a ball it receives only later, at element 2 .pass A1 → A2.: a link backward in time"
  "same_step_catch|element 2 .pass A2 → A3.: A2 passes in step 1, the step in which it catches the ball"
  "steps_out_of_order|element 2 .move A3.: step 2 comes before step 3 of element 1: a link backward in time"
  "unknown_player|element 1 .pass A1 → A9.: unknown player 'A9' .players: A1, A2, A3, D1."
  "defender_passes|element 1 .pass D1 → A1.: D1 is a defender: only attackers pass"
  "pass_to_defender|element 1 .pass A1 → D1.: D1 is a defender: a pass goes to an attacker"
  "shot_without_ball|element 2 .shoot A1.: A1 shoots without the ball .A2 holds it since element 1"
  "pass_after_shot|element 2 .pass A1 → A2.: A1 passes without the ball: nobody holds it after element 1 .shoot A1."
  "dribble_after_pass|element 2 .move A1.: A1 dribbles without the ball .A2 holds it since element 1"
  "run_with_ball|element 1 .move A1.: A1 holds the ball: a ball holder moves by dribbling"
  "screen_with_ball|element 1 .screen A1 on D1.: A1 holds the ball: pass it before setting a screen"
  "feint_without_catch|element 1 .feint A2.: a feint leads to a catch .Catch -> Feint catch., but A2 never catches"
  "unrealisable_role|element 2 .move A1.: A1's role 'hold shoot run' is not realisable under basketball.mg .SA.: no string of SA has 'hold shoot run' as a subsequence"
  "marks_teammate|player D1 marks D2, a defender: defenders mark attackers"
  "duplicate_player|players 1 and 2 are both named 'A1'")
foreach(entry IN LISTS infeasible)
  string(FIND "${entry}" "|" bar)
  string(SUBSTRING "${entry}" 0 ${bar} name)
  math(EXPR rest "${bar} + 1")
  string(SUBSTRING "${entry}" ${rest} -1 expected)
  mogra_cli_test(diagram_infeasible_${name} STANDALONE CODE 1 MATCH "${name}.json: infeasible: ${expected}"
    ARGS diagram check --grammar ${bb} ${diagrams}/infeasible/${name}.json)
endforeach()
mogra_cli_test(diagram_infeasible_json STANDALONE CODE 1
  MATCH "\"feasible\": false,.*\"reason\": \"element 1 .pass A1 → A1.: a pass to oneself"
  ARGS diagram check --json --grammar ${bb} ${diagrams}/infeasible/pass_to_self.json)

# Usage, unreadable and malformed files: exit 2, the message on stderr.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/diagram_syntax.json "{\n  \"court\": {\"rim\": [0, 0]},\n  \"players\": [,]\n}\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/diagram_team.json
  "{\"court\": {\"rim\": [0, 0]}, \"players\": [{\"id\": \"A1\", \"team\": \"red\", \"start\": [0, 1]}], \"elements\": []}\n")
mogra_cli_test(diagram_syntax STANDALONE CODE 2 MATCH "mogra: error: .*diagram_syntax.json:3:15: invalid JSON"
  ARGS diagram check --grammar ${bb} ${CMAKE_CURRENT_BINARY_DIR}/diagram_syntax.json)
mogra_cli_test(diagram_bad_team STANDALONE CODE 2
  MATCH "diagram_team.json: /players/0/team: expected \"offense\" or \"defense\", found \"red\""
  ARGS diagram check --grammar ${bb} ${CMAKE_CURRENT_BINARY_DIR}/diagram_team.json)
mogra_cli_test(diagram_missing STANDALONE CODE 2 MATCH "cannot open '/nonexistent.json'"
  ARGS diagram check --grammar ${bb} /nonexistent.json)
mogra_cli_test(diagram_bad_grammar STANDALONE CODE 2 MATCH "undefined.mg:2:8"
  ARGS diagram check --grammar ${bad_grammars}/undefined.mg ${diagrams}/screen.json)
mogra_cli_test(diagram_needs_file STANDALONE CODE 2 MATCH "file is required" ARGS diagram check)
mogra_cli_test(diagram_needs_subcommand STANDALONE CODE 2 MATCH "mogra diagram needs one of: check" ARGS diagram)
