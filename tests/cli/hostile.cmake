# CLI tests for hostile input (issue 16): JSON nested 100,000 deep, grammars that made the
# determinism report blow up, duplicate start symbols, near-miss BVH files with --lenient, and a
# skeleton without legs. The large inputs are generated here, not kept in the repository.
set(hostile "${CMAKE_CURRENT_BINARY_DIR}/hostile")
file(MAKE_DIRECTORY ${hostile})
string(REPEAT "[" 100000 open)
string(REPEAT "]" 100000 close)
file(WRITE ${hostile}/deep.json "${open}${close}\n")
# The issue's grammars: one nonterminal with N alternatives `a | a | …`, N distinct recursive
# alternatives, 200,000 alternatives, and a chain of 20,000 nonterminals.
foreach(n 2000 8000 200000)
  math(EXPR rest "${n} - 1")
  string(REPEAT " | a" ${rest} alternatives)
  file(WRITE ${hostile}/same_${n}.mg "start S\nS -> a${alternatives}\n")
endforeach()
set(distinct "")
foreach(i RANGE 1 7999)
  math(EXPR t "(${i} * 7919) % 8000")
  string(APPEND distinct " | t${t} S")
endforeach()
file(WRITE ${hostile}/distinct_8000.mg "start S\nS -> t0 S${distinct} | ε\n")
set(chain "start N0\n")
foreach(i RANGE 0 19998)
  math(EXPR next "${i} + 1")
  string(APPEND chain "N${i} -> a N${next} | b\n")
endforeach()
file(WRITE ${hostile}/chain_20000.mg "${chain}N19999 -> a\n")
file(WRITE ${hostile}/duplicate_start.mg "start SA SA SD\nSA -> a\nSD -> b\n")

mogra_cli_test(deep_diagram STANDALONE CODE 2
  MATCH "deep.json:1:65: JSON nested deeper than 64 levels of arrays and objects \\(expected at most 64, found more\\)"
  ARGS diagram check ${hostile}/deep.json)
mogra_cli_test(deep_weights STANDALONE CODE 2 MATCH "deep.json:1:65: JSON nested deeper than 64 levels"
  ARGS synth ${PROJECT_SOURCE_DIR}/examples/diagrams/screen.json --weights ${hostile}/deep.json -o ${hostile}/out)
mogra_cli_test(deep_labels CODE 1 MATCH "deep.json:1:65: JSON nested deeper than 64 levels"
  ARGS --db ${cli_db} segment --all --method labels --file ${hostile}/deep.json)

mogra_cli_test(grammar_same_2000 STANDALONE CODE 0
  MATCH "LL\\(1\\): no, 1 conflict.*'S -> a' and 'S -> a' and .* and 1980 more all start with a.*LR\\(1\\) from S: no, 1 conflict.*reduce/reduce on end of input"
  ARGS grammar check ${hostile}/same_2000.mg)
mogra_cli_test(grammar_same_200000 STANDALONE CODE 0
  MATCH "200000 productions.*LL\\(1\\): no, 1 conflict.*and 199980 more all start with a.*LR\\(1\\) from S: no, 1 conflict"
  ARGS grammar check ${hostile}/same_200000.mg)
mogra_cli_test(grammar_distinct_8000 STANDALONE CODE 0
  MATCH "8000 terminals.*LL\\(1\\): yes.*LR\\(1\\) from S: report skipped: more than [0-9]+ items. validation is unaffected"
  ARGS grammar check ${hostile}/distinct_8000.mg)
mogra_cli_test(grammar_distinct_8000_validates STANDALONE CODE 0 MATCH "^valid"
  ARGS validate --grammar ${hostile}/distinct_8000.mg t17 t3 t0 t7999)
mogra_cli_test(grammar_chain_20000 STANDALONE CODE 0 MATCH "2 terminals, 20000 nonterminals, 39999 productions.*LL\\(1\\): yes"
  ARGS grammar check ${hostile}/chain_20000.mg)
mogra_cli_test(grammar_duplicate_start STANDALONE CODE 2
  MATCH "duplicate_start.mg:1:10: start symbol 'SA' listed twice \\(first at line 1, column 7\\)"
  ARGS grammar check ${hostile}/duplicate_start.mg)

# Near-miss BVH files: refused strictly, accepted with --lenient, each acceptance a warning that
# names the line and is kept on the take.
set(lenient_db "${CMAKE_CURRENT_BINARY_DIR}/lenient.mogra")
set(lenient_data "${cli_data}/lenient")
function(mogra_lenient_step name)
  mogra_cli_step(lenient ${name} FIXTURE cli_lenient_db LOCK cli_lenient_db DB ${lenient_db} ${ARGN})
endfunction()
add_test(NAME cli_lenient_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${lenient_db})
set_tests_properties(cli_lenient_setup PROPERTIES FIXTURES_SETUP cli_lenient_db LABELS "unit;cli")
mogra_lenient_step(init CODE 0 MATCH "created" ARGS init ${lenient_db})
mogra_lenient_step(strict_extra CODE 1
  MATCH "extra_frame.bvh:41:1: frame count mismatch: 'Frames: 3' \\(line 36\\) but 1 more non-empty line\\(s\\) follow the last frame"
  ARGS import ${lenient_data}/extra_frame.bvh)
mogra_lenient_step(strict_missing CODE 1 MATCH "missing_frames.bvh:.*'Frames: 5' \\(line 36\\) but only 3 frame line\\(s\\) found"
  ARGS import ${lenient_data}/missing_frames.bvh)
mogra_lenient_step(strict_trailing CODE 1 MATCH "trailing_text.bvh:41:1: frame count mismatch"
  ARGS import ${lenient_data}/trailing_text.bvh)
mogra_lenient_step(strict_cut_off CODE 1 MATCH "cut_off.bvh:41:9: frame 4 has 4 values, expected 7"
  ARGS import ${lenient_data}/cut_off.bvh)
mogra_lenient_step(lenient CODE 0
  MATCH "imported 4 file\\(s\\) as 4 take\\(s\\), 13 frames.*warning: .*cut_off.bvh:41:1: the last line is not a whole frame and the file ends without a newline.*warning: .*cut_off.bvh:41:1: 'Frames: 4' \\(line 36\\) but only 3 frame line\\(s\\): imported 3 frames.*warning: .*extra_frame.bvh:41:1: 'Frames: 3' \\(line 36\\) but 1 more frame line\\(s\\) follow: imported all 4 frames.*warning: .*missing_frames.bvh:41:1: 'Frames: 5' \\(line 36\\) but only 3 frame line\\(s\\): imported 3 frames.*warning: .*trailing_text.bvh:41:1: ignored 2 line\\(s\\) of trailing text after the last frame, from 'exported by TrackerTool 2.1'"
  ARGS import --lenient ${lenient_data})
mogra_lenient_step(info_warnings CODE 0
  MATCH "frames +4 at.*lenient +1 warning\\(s\\) accepted by import --lenient:.*extra_frame.bvh:41:1: 'Frames: 3' \\(line 36\\) but 1 more frame line"
  ARGS info take:2)
mogra_lenient_step(info_json CODE 0 MATCH "\"import_warnings\": ..*trailing_text.bvh:41:1: ignored 2 line"
  ARGS info --json take:4)
mogra_lenient_step(check CODE 0 MATCH "consistent" ARGS check)
# A skeleton without legs (a VR tracker: root, head, two hands) is not measured as if it had one.
mogra_lenient_step(no_legs CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/vr_tracker.bvh)
mogra_lenient_step(no_legs_unit CODE 0 MATCH "unit +m, 1 m per file unit \\(no leg chain. assumed metres. override with --scale\\)"
  ARGS info take:5)
