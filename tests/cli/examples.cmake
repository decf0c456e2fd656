# Segmentation by example (issue 15, point 1), one step after another on its own database:
# walker.bvh is a synthetic 90-frame walk of three identical 30-frame cycles, so one confirmed
# cycle finds the other two.
set(examples_db "${CMAKE_CURRENT_BINARY_DIR}/examples.mogra")
function(mogra_examples_step name)
  mogra_cli_step(examples ${name} FIXTURE cli_examples DB ${examples_db} WHO ana ${ARGN})
endfunction()
add_test(NAME cli_examples_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${examples_db})
set_tests_properties(cli_examples_setup PROPERTIES FIXTURES_SETUP cli_examples LABELS "unit;cli")
mogra_cli_test(help_segment_examples STANDALONE CODE 0 MATCH "examples \\(segments like example clips.*--symbol.*--example.*--max-examples.*--min-confidence.*--json"
               ARGS segment --help)
mogra_examples_step(init CODE 0 MATCH "created" ARGS init ${examples_db})
mogra_examples_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/walker.bvh)
mogra_examples_step(no_confirmed CODE 1 MATCH "no confirmed clip of 'walk' to use as an example \\(no symbol has a confirmed clip yet\\)"
                    ARGS segment take:1 --method examples --symbol walk)
mogra_examples_step(confirm CODE 0 MATCH "added clip:1" ARGS clip add take:1 0 30 walk --confirm)
mogra_examples_step(run CODE 0 MATCH "walk: 1 example\\(s\\), reference cost 0\\.750 \\(default: a single example\\), 2 proposal\\(s\\).*2 clip\\(s\\) added.*1 confirmed clip\\(s\\) kept"
                    ARGS segment --all --method examples --symbol walk)
mogra_examples_step(proposed CODE 0 MATCH "clip:2 +take:1 +30 +60 +30 +walk +proposed +0\\.9.*segment:examples.*clip:3 +take:1 +60 +90 +30 +walk +proposed"
                    ARGS query --status proposed)
mogra_examples_step(again CODE 0 MATCH "0 clip\\(s\\) added, 2 already there" ARGS segment --all --method examples --symbol walk)
mogra_examples_step(json CODE 0 MATCH "\"example\": \"take:1:0-30\".*\"proposals\": .*\"take\": \"take:1\".*\"reference\": \"default\""
                    ARGS segment take:1 --method examples --example take:1:0-30 --symbol stride --json)
mogra_examples_step(undo CODE 0 MATCH "undid 'segment take:1 --method examples --symbol stride --example take:1:0-30'" ARGS undo)
mogra_examples_step(needs_symbol CODE 2 MATCH "--method examples needs --symbol S" ARGS segment --all --method examples)
mogra_examples_step(range_needs_one_symbol CODE 2 MATCH "--example take:1:0-10 names frames, not a clip: give exactly one --symbol for it \\(found 0\\)"
                    ARGS segment --all --method examples --example take:1:0-10)
mogra_examples_step(bad_example CODE 2 MATCH "--example 'take:1:ten-20': expected clip:N or take:N:FIRST-END, found frames that are not whole numbers"
                    ARGS segment --all --method examples --example take:1:ten-20 --symbol walk)
mogra_examples_step(past_end CODE 1 MATCH "--example take:1:10-900: expected FIRST < END <= 90 \\(the frames of take:1\\), found 10-900"
                    ARGS segment --all --method examples --example take:1:10-900 --symbol walk)
mogra_examples_step(too_short CODE 1 MATCH "example take:1:0-2 \\(walk\\): expected at least 4 feature rows \\(4 frames\\), found 2 frames"
                    ARGS segment --all --method examples --example take:1:0-2 --symbol walk)
mogra_examples_step(missing_clip CODE 1 MATCH "no clip:9" ARGS segment --all --method examples --example clip:9)
mogra_examples_step(symbol_elsewhere CODE 2 MATCH "--symbol and --example are for --method examples" ARGS segment --all --method speed --symbol walk)
