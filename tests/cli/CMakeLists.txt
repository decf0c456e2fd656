# CLI tests: exit codes and error messages of the real `mogra` executable.
set(cli_db "${CMAKE_CURRENT_BINARY_DIR}/cli.mogra")
set(cli_data "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(cli_out "${CMAKE_CURRENT_BINARY_DIR}/out")

# mogra_cli_test(NAME CODE n [MATCH regex] [NO_MATCH regex] [SETUP|CLEANUP] ARGS args...)
function(mogra_cli_test name)
  cmake_parse_arguments(ARG "SETUP;STANDALONE" "CODE;MATCH;NO_MATCH" "ARGS" ${ARGN})
  set(command "$<TARGET_FILE:mogra>")
  foreach(arg IN LISTS ARG_ARGS)
    string(APPEND command "|${arg}")
  endforeach()
  set(defines -DCOMMAND=${command} -DEXPECT_CODE=${ARG_CODE})
  if(DEFINED ARG_MATCH)
    list(APPEND defines "-DEXPECT_MATCH=${ARG_MATCH}")
  endif()
  if(DEFINED ARG_NO_MATCH)
    list(APPEND defines "-DEXPECT_NO_MATCH=${ARG_NO_MATCH}")
  endif()
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} ${defines} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS "unit;cli" ENVIRONMENT "MOGRA_DB=")
  if(ARG_SETUP)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_SETUP cli_db FIXTURES_REQUIRED cli_clean)
  elseif(NOT ARG_STANDALONE)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_REQUIRED cli_db)
  endif()
endfunction()

# mogra_cli_step(CHAIN NAME CODE n [MATCH regex] [NO_MATCH regex] [LOCK lock] [FIXTURE fixture]
#                [DB path] [WHO name] ARGS args...): test cli_<CHAIN>_<NAME>, one step of a scripted
# session. It runs after the chain's previous step (DEPENDS) and under the chain's lock (LOCK,
# default cli_<CHAIN>), requires FIXTURE when given, and gets `--db DB` and `--who WHO` before its
# ARGS when given. The chain's last step is a global property, so that a chain can span files.
function(mogra_cli_step chain name)
  cmake_parse_arguments(ARG "" "CODE;MATCH;NO_MATCH;LOCK;FIXTURE;DB;WHO" "ARGS" ${ARGN})
  set(test cli_${chain}_${name})
  set(options)
  if(DEFINED ARG_MATCH)
    list(APPEND options MATCH "${ARG_MATCH}")
  endif()
  if(DEFINED ARG_NO_MATCH)
    list(APPEND options NO_MATCH "${ARG_NO_MATCH}")
  endif()
  set(prefix)
  if(DEFINED ARG_DB)
    list(APPEND prefix --db ${ARG_DB})
  endif()
  if(DEFINED ARG_WHO)
    list(APPEND prefix --who ${ARG_WHO})
  endif()
  mogra_cli_test(${chain}_${name} STANDALONE CODE ${ARG_CODE} ${options} ARGS ${prefix} ${ARG_ARGS})
  if(NOT DEFINED ARG_LOCK)
    set(ARG_LOCK cli_${chain})
  endif()
  set_tests_properties(${test} PROPERTIES RESOURCE_LOCK ${ARG_LOCK})
  if(DEFINED ARG_FIXTURE)
    set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED ${ARG_FIXTURE})
  endif()
  get_property(previous GLOBAL PROPERTY MOGRA_CLI_CHAIN_${chain})
  if(previous)
    set_tests_properties(${test} PROPERTIES DEPENDS ${previous})
  endif()
  set_property(GLOBAL PROPERTY MOGRA_CLI_CHAIN_${chain} ${test})
endfunction()

add_test(NAME cli_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${cli_db} ${cli_out})
set_tests_properties(cli_clean PROPERTIES FIXTURES_SETUP cli_clean LABELS "unit;cli")

# Help and usage.
mogra_cli_test(help STANDALONE CODE 0 MATCH "init.*takes.*info.*import.*export.*check" ARGS --help)
foreach(command init import takes info export check)
  mogra_cli_test(help_${command} STANDALONE CODE 0 MATCH "Usage:.*${command}" ARGS ${command} --help)
endforeach()
mogra_cli_test(no_command STANDALONE CODE 2 MATCH "a command is required.*init .*import .*annotate " ARGS)
mogra_cli_test(unknown_command STANDALONE CODE 2 MATCH "unknown command 'frobnicate'" ARGS frobnicate)
# Issue 22 item 11: typos get the nearest command or option.
mogra_cli_test(typo_command STANDALONE CODE 2 MATCH "'tkaes' is not known to mogra: did you mean takes\\?" ARGS tkaes)
mogra_cli_test(typo_subcommand STANDALONE CODE 2 MATCH "'shwo' is not known to mogra clip: did you mean show\\?"
               ARGS clip shwo clip:1)
mogra_cli_test(missing_subcommand STANDALONE CODE 2 MATCH "mogra clip needs one of: add, split, merge, trim, rm, show" ARGS clip)
mogra_cli_test(missing_argument STANDALONE CODE 2 MATCH "mogra: error: first is required \\(mogra clip add --help\\)" ARGS clip add take:1)
mogra_cli_test(typo_option STANDALONE CODE 2 MATCH "option '--jsno' is not known to mogra takes: did you mean --json\\?"
               ARGS takes --jsno)
# Issue 12: --help says where the default grammar comes from.
mogra_cli_test(help_default_grammar STANDALONE CODE 0
               MATCH "grammars/basketball.mg in the working directory when it is there, else the copy in the source tree"
               ARGS synth --help)
mogra_cli_test(version STANDALONE CODE 0 MATCH "mogra 0\\.1\\.0" ARGS --version)
mogra_cli_test(no_database STANDALONE CODE 1 MATCH "no mogra database at '/nonexistent/x.mogra'"
               ARGS --db /nonexistent/x.mogra takes)

# The fixture: a database with one take.
mogra_cli_test(init SETUP CODE 0 MATCH "created mogra database" ARGS init ${cli_db})
mogra_cli_test(import_setup SETUP CODE 0 MATCH "imported 1 file\\(s\\) as 1 take\\(s\\), 3 frames"
               ARGS --db ${cli_db} import ${cli_data}/tiny.bvh --performer Ana --session s1)
set_tests_properties(cli_import_setup PROPERTIES DEPENDS cli_init)

mogra_cli_test(init_again CODE 1 MATCH "already holds a mogra database" ARGS init ${cli_db})
mogra_cli_test(reimport CODE 0 MATCH "already imported as take:1 \\(same SHA-256\\), nothing to do"
               ARGS --db ${cli_db} import ${cli_data}/tiny.bvh)
mogra_cli_test(import_bad_value CODE 1
               MATCH "bad_values.bvh:15:3: expected a finite number \\(NaN and infinity are not motion\\), found 'nan'"
               ARGS --db ${cli_db} import ${cli_data}/bad_values.bvh)
mogra_cli_test(import_missing CODE 1 MATCH "cannot open '.*missing.bvh': No such file"
               ARGS --db ${cli_db} import ${cli_data}/missing.bvh)
mogra_cli_test(import_bad_scale CODE 2 MATCH "--scale expects m, cm, mm, in, ft, cmu or metres per unit, found 'furlong'"
               ARGS --db ${cli_db} import ${cli_data}/tiny.bvh --scale furlong)
mogra_cli_test(import_needs_inputs CODE 2 MATCH "inputs is required" ARGS --db ${cli_db} import)
mogra_cli_test(takes_table CODE 0 MATCH "ID +NAME +FRAMES.*take:1 +tiny +3 +30\\.0.*Ana +s1.*1 take\\(s\\)"
               ARGS --db ${cli_db} takes)
mogra_cli_test(takes_json CODE 0 MATCH "\"ref\": \"take:1\".*\"unit\": \"cm\"" ARGS --db ${cli_db} takes --json)
mogra_cli_test(info CODE 0 MATCH "take:1  tiny.*unit +cm, 0\\.01 m per file unit.*LeftLeg +LeftUpLeg +Zrotation Xrotation Yrotation"
               ARGS --db ${cli_db} info take:1)
mogra_cli_test(info_json CODE 0 MATCH "\"skeleton\": .*\"offset_m\"" ARGS --db ${cli_db} info take:1 --json)
mogra_cli_test(info_unknown CODE 1 MATCH "no take:99 in" ARGS --db ${cli_db} info take:99)
mogra_cli_test(info_bad_ref CODE 2 MATCH "expected take:<id> \\(or the take's number\\), found 'clip:1'" ARGS --db ${cli_db} info clip:1)
mogra_cli_test(export_bvh CODE 0 MATCH "wrote .*tiny.bvh" ARGS --db ${cli_db} export take:1 --format bvh --units original -o ${cli_out}/tiny.bvh --parents)
mogra_cli_test(export_csv CODE 0 MATCH "wrote" ARGS --db ${cli_db} export take:1 -f csv -o ${cli_out}/tiny.csv --parents)
mogra_cli_test(export_glb CODE 0 MATCH "wrote .*glTF binary" ARGS --db ${cli_db} export take:1 -f gltf -o ${cli_out}/tiny.glb --parents)
mogra_cli_test(export_frames CODE 0 MATCH "frames .1, 3\\)" ARGS --db ${cli_db} export take:1 -f bvh --frames 1:3 -o ${cli_out}/part.bvh --parents)
mogra_cli_test(export_bad_frames CODE 2 MATCH "--frames expects FIRST:END within \\[0, 3\\], found '2:9'"
               ARGS --db ${cli_db} export take:1 -f bvh --frames 2:9 -o ${cli_out}/x.bvh)
mogra_cli_test(export_bad_format CODE 2 MATCH "xyz" ARGS --db ${cli_db} export take:1 -f xyz -o ${cli_out}/x)
mogra_cli_test(export_bad_units CODE 2 MATCH "--units expects original" ARGS --db ${cli_db} export take:1 -f bvh --units parsecs -o ${cli_out}/x.bvh)
mogra_cli_test(export_unwritable CODE 1 MATCH "cannot write '/proc/x.bvh'" ARGS --db ${cli_db} export take:1 -f bvh -o /proc/x.bvh)
mogra_cli_test(check CODE 0 MATCH "checked 1 take\\(s\\): consistent" ARGS --db ${cli_db} check)
mogra_cli_test(check_json CODE 0 MATCH "\"consistent\": true" ARGS --db ${cli_db} check --json)
# Issue 18: the take store's layouts, mogra migrate, import --precision.
mogra_cli_test(check_json_layouts CODE 0 MATCH "\"takes_by_layout\": {[^}]*\"2\": 1"
               ARGS --db ${cli_db} check --json)
mogra_cli_test(migrate_nothing CODE 0 MATCH "every take file is in layout 2 already, nothing to do"
               ARGS --db ${cli_db} migrate)
mogra_cli_test(migrate_dry_run_json CODE 0 MATCH "\"pending\": 0" ARGS --db ${cli_db} migrate --dry-run --json)
mogra_cli_test(help_migrate STANDALONE CODE 0 MATCH "Usage:.*migrate.*--dry-run" ARGS migrate --help)
mogra_cli_test(import_precision_bad CODE 2
               MATCH "--precision: expected 'lossless', 'lossy' \\(0.1 mm\\) or a positive FK error bound.*found '1parsec'"
               ARGS --db ${cli_db} import ${cli_data}/walker.bvh --precision 1parsec)
mogra_cli_test(takes_json_layout CODE 0 MATCH "\"layout\": 2" ARGS --db ${cli_db} takes --json)
set_tests_properties(cli_reimport cli_import_bad_value cli_import_missing cli_takes_table cli_takes_json cli_info
                     cli_export_bvh cli_check PROPERTIES DEPENDS cli_import_setup)
# tiny.bvh is written in mogra's own layout, so its export is byte-identical: same SHA-256.
mogra_cli_test(import_exported CODE 0 MATCH "already imported as take:1" ARGS --db ${cli_db} import ${cli_out}/tiny.bvh)
set_tests_properties(cli_export_bvh PROPERTIES FIXTURES_SETUP cli_exported)
set_tests_properties(cli_import_exported PROPERTIES FIXTURES_REQUIRED "cli_db;cli_exported"
                     DEPENDS "cli_takes_table;cli_takes_json;cli_info;cli_check;cli_check_json")

# Labelling commands, one step after another on their own database.
set(clips_db "${CMAKE_CURRENT_BINARY_DIR}/clips.mogra")
# mogra_clip_step(NAME CODE n MATCH regex ARGS ...): runs after the previous step. Regexes avoid
# '[': CMake treats an unbalanced bracket in a list element as the start of a bracket argument.
function(mogra_clip_step name)
  mogra_cli_step(clips ${name} FIXTURE cli_clips DB ${clips_db} WHO ana ${ARGN})
endfunction()
add_test(NAME cli_clips_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${clips_db})
set_tests_properties(cli_clips_setup PROPERTIES FIXTURES_SETUP cli_clips LABELS "unit;cli")
mogra_clip_step(init CODE 0 MATCH "created" ARGS init ${clips_db})
mogra_clip_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/tiny.bvh)
mogra_clip_step(add CODE 0 MATCH "added clip:1  take:1 .0, 2\\) walk proposed \\(version 1\\)" ARGS clip add take:1 0 2 walk --tag t1)
mogra_clip_step(add_out_of_range CODE 1 MATCH "frames .0, 9\\) run past the end of take:1 \\(3 frames: the last end is 3\\)" ARGS clip add take:1 0 9 walk)
mogra_clip_step(add_bad_ref CODE 2 MATCH "expected take:<id> \\(or the take's number\\), found 'clip:1'" ARGS clip add clip:1 0 2 walk)
mogra_clip_step(split CODE 0 MATCH "kept clip:1  take:1 .0, 1\\).*added clip:2  take:1 .1, 2\\)" ARGS clip split clip:1 1)
mogra_clip_step(label CODE 0 MATCH "labelled clip:2 .* run confirmed \\(version 2\\)" ARGS label clip:2 run --confirm)
mogra_clip_step(label_conflict CODE 1 MATCH "clip:2 was changed by someone else \\(it is at version 2, you edited version 1\\)"
                ARGS label clip:2 dash --expect-version 1)
mogra_clip_step(query CODE 0 MATCH "clip:2 +take:1 +1 +2 +1 +run +confirmed.*1 clip\\(s\\)" ARGS query --status confirmed)
mogra_clip_step(query_json CODE 0 MATCH "\"symbol\": \"walk\"" ARGS query --symbol walk --json)
# Issue 12: references are "take:N"/"clip:N" strings in every --json output (docs/json.md).
mogra_clip_step(query_json_refs CODE 0 MATCH "\"ref\": \"clip:1\",.*\"take\": \"take:1\"" ARGS query --symbol walk --json)
mogra_clip_step(stats CODE 0 MATCH "run +1 +1 +0\\.0.*walk +1 +0.*confirmed fraction: 50\\.0% of 2 clip\\(s\\)" ARGS stats)
mogra_clip_step(log CODE 0 MATCH "ana +label clip:2 run --confirm +update clip:2" ARGS log)
mogra_clip_step(undo CODE 0 MATCH "undid 'label clip:2 run --confirm' by ana" ARGS undo)
mogra_clip_step(after_undo CODE 0 MATCH "clip:2 +take:1 +1 +2 +1 +walk +proposed" ARGS query)
mogra_clip_step(event CODE 0 MATCH "added event:1 release at take:1 frame 1" ARGS event add take:1 1 release)
mogra_clip_step(has_event CODE 0 MATCH "clip:2.*1 clip\\(s\\)" ARGS query --has-event release)
mogra_clip_step(export_clip CODE 0 MATCH "clip:2 of take:1, frames .1, 2\\)" ARGS export clip:2 -f bvh -o ${cli_out}/clip2.bvh --parents)
mogra_clip_step(merge CODE 0 MATCH "merged into clip:1  take:1 .0, 2\\)" ARGS clip merge clip:1 clip:2)
mogra_clip_step(rm CODE 0 MATCH "removed clip:1" ARGS clip rm clip:1)
mogra_clip_step(undo_rm CODE 0 MATCH "undid 'clip rm clip:1'" ARGS undo)
mogra_clip_step(confirm_none CODE 2 MATCH "confirm expects clip:<id>" ARGS confirm)
# Segmentation and label tracks on the same database (tiny.bvh is 3 frames: too short to cut).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/labels_bad.csv "take,first,end,symbol\ntake:1,0,99,walk\nnope,0,2,walk\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/labels_good.csv "take,first,end,symbol\ntiny,0,1,idle\ntake:1,1,3,walk\n")
mogra_clip_step(labels_bad CODE 1
                MATCH "labels_bad.csv:2:10: expected end <= 3.*labels_bad.csv:3:1: unknown take 'nope'.*2 problem\\(s\\) in 2 row\\(s\\); no row was applied"
                ARGS segment --method labels --file ${CMAKE_CURRENT_BINARY_DIR}/labels_bad.csv)
mogra_clip_step(labels_good CODE 0 MATCH "applied 2 label row\\(s\\) from .*labels_good.csv \\(CSV\\) to 1 take\\(s\\): 2 clip\\(s\\) added"
                ARGS segment --method labels --file ${CMAKE_CURRENT_BINARY_DIR}/labels_good.csv)
mogra_clip_step(labels_export CODE 0 MATCH "wrote 2 label row\\(s\\) to .*labels.csv as CSV" ARGS labels export ${cli_out}/labels.csv --parents)
# tiny.bvh's legs end in End Sites under LeftLeg: no foot joint, and the message says so.
mogra_clip_step(segment_contacts CODE 1 MATCH "1 take\\(s\\) failed.*take:1 \\(tiny\\): no legs found" ARGS segment --all)
mogra_clip_step(segment_bad_method CODE 2 MATCH "--method: .*not in" ARGS segment --all --method magic)
mogra_clip_step(segment_needs_takes CODE 2 MATCH "give take:<id>… or --all" ARGS segment)
mogra_clip_step(relate_bad CODE 2 MATCH "expected clip:<id> \\(or the clip's number\\), found 'take:1'" ARGS relate take:1 clip:1 pass->catch)
mogra_clip_step(relate_no_legs CODE 1 MATCH "no legs found" ARGS relate clip:3 clip:4 pass->catch)
mogra_clip_step(label_usage CODE 2 MATCH "label expects clip:<id> SYMBOL, or --propagate" ARGS label clip:3)
mogra_clip_step(propagate_needs_confirmed CODE 1 MATCH "no confirmed clips to learn from" ARGS label --propagate)

# Transition index (issue 5), one step after another on its own database. walker.bvh is a
# synthetic 90-frame walk on the TinyBvh skeleton (legs with feet), so clips get boundary features.
set(index_db "${CMAKE_CURRENT_BINARY_DIR}/index.mogra")
function(mogra_index_step name)
  mogra_cli_step(index ${name} FIXTURE cli_index DB ${index_db} ${ARGN})
endfunction()
add_test(NAME cli_index_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${index_db} ${CMAKE_CURRENT_BINARY_DIR}/index-costs.exr ${CMAKE_CURRENT_BINARY_DIR}/index-costs.png)
set_tests_properties(cli_index_setup PROPERTIES FIXTURES_SETUP cli_index LABELS "unit;cli")
mogra_cli_test(help_index STANDALONE CODE 0 MATCH "Usage:.*index.*--rebuild" ARGS index --help)
mogra_cli_test(help_transitions STANDALONE CODE 0 MATCH "Usage:.*transitions.*--symbol.*--k.*--matrix" ARGS transitions --help)
mogra_index_step(init CODE 0 MATCH "created" ARGS init ${index_db})
mogra_index_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/walker.bvh)
mogra_index_step(add1 CODE 0 MATCH "added clip:1" ARGS clip add take:1 0 30 walk)
mogra_index_step(add2 CODE 0 MATCH "added clip:2" ARGS clip add take:1 30 60 walk)
mogra_index_step(add3 CODE 0 MATCH "added clip:3" ARGS clip add take:1 60 90 run)
mogra_index_step(check_missing CODE 0 MATCH "consistent.*index-missing: no transition index yet \\(run 'mogra index'\\)" ARGS check)
mogra_index_step(build CODE 0 MATCH "built the transition index \\(it was missing\\): 3 clip\\(s\\) of 2 symbol\\(s\\).*run +1 +0.*walk +2 +0" ARGS index)
mogra_index_step(fresh CODE 0 MATCH "the transition index is fresh: 3 clip\\(s\\)" ARGS index)
# Issue 21: which search each range gets, and why (the threshold and where it came from).
mogra_index_step(explain CODE 0 MATCH "every query is answered by the exact search.*threshold no limit: measured by mogra_bench_transitions.*walk +2 +exact +2 rows, no FLANN threshold: exact search" ARGS index --explain)
mogra_index_step(check_fresh CODE 0 MATCH "consistent" NO_MATCH "index-" ARGS check)
mogra_index_step(json CODE 0 MATCH "\"built\": true.*\"clips\": 3" ARGS index --rebuild --json)
mogra_index_step(next CODE 0 MATCH "clip:1 \\(walk, take:1 frames .0, 30\\)\\): the 2 best clips to follow it.*RANK +CLIP.* 1 +clip:2 +walk +proposed +take:1 +.30, 60\\) +0\\.0000"
                 ARGS transitions clip:1 --k 2)
mogra_index_step(next_symbol CODE 0 MATCH "\"clip\": \"clip:3\".*\"symbol\": \"run\"" ARGS transitions clip:2 --symbol run --json)
mogra_index_step(prev CODE 0 MATCH "best clips to precede it.*clip:1 +walk" ARGS transitions clip:2 --prev --flann)
mogra_index_step(exact CODE 0 MATCH "exact search" ARGS transitions clip:2 --exact --k 1)
mogra_index_step(unknown_clip CODE 1 MATCH "clip:99" ARGS transitions clip:99)
mogra_index_step(bad_ref CODE 2 MATCH "expected clip:<id> \\(or the clip's number\\), found 'take:1'" ARGS transitions take:1)
mogra_index_step(no_args CODE 2 MATCH "give clip:<id> or --matrix" ARGS transitions)
mogra_index_step(unknown_symbol CODE 1 MATCH "no indexed clip has the symbol 'moonwalk'" ARGS transitions clip:1 --symbol moonwalk)
mogra_index_step(matrix_needs_output CODE 2 MATCH "--matrix needs -o FILE.exr" ARGS transitions --matrix)
mogra_index_step(matrix CODE 0 MATCH "wrote .*index-costs.exr \\(3 x 3 transition costs.*index-costs.png \\(heat map" ARGS transitions --matrix -o ${CMAKE_CURRENT_BINARY_DIR}/index-costs.exr)
mogra_index_step(relabel CODE 0 MATCH "labelled clip:3" ARGS label clip:3 walk)
mogra_index_step(check_stale CODE 0 MATCH "index-stale: transition index is stale: built from catalog revision" ARGS check)
mogra_index_step(auto_rebuild CODE 0 MATCH "the transition index was stale; built it \\(3 clips\\).*clip:3 +walk" ARGS transitions clip:2 --symbol walk)
include(issue22.cmake)
include(takes.cmake)
include(grammar.cmake)
include(diagram.cmake)
include(synth.cmake)
include(hostile.cmake)
include(examples.cmake)
include(agreement.cmake)
include(import_formats.cmake)
