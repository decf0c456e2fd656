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
  set_tests_properties(cli_${name} PROPERTIES LABELS "unit;cli" ENVIRONMENT "MOGRA_DB=;MOGRA_CRASH_AT=")
  if(ARG_SETUP)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_SETUP cli_db FIXTURES_REQUIRED cli_clean)
  elseif(NOT ARG_STANDALONE)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_REQUIRED cli_db)
  endif()
endfunction()

add_test(NAME cli_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${cli_db} ${cli_out})
set_tests_properties(cli_clean PROPERTIES FIXTURES_SETUP cli_clean LABELS "unit;cli")

# Help and usage.
mogra_cli_test(help STANDALONE CODE 0 MATCH "init.*takes.*info.*import.*export.*check" ARGS --help)
foreach(command init import takes info export check)
  mogra_cli_test(help_${command} STANDALONE CODE 0 MATCH "Usage:.*${command}" ARGS ${command} --help)
endforeach()
mogra_cli_test(no_command STANDALONE CODE 2 MATCH "a command is required: init, import, takes, info, export, check" ARGS)
mogra_cli_test(unknown_command STANDALONE CODE 2 MATCH "not expected: frobnicate" ARGS frobnicate)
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
mogra_cli_test(info_bad_ref CODE 2 MATCH "expected take:<id>, found 'clip:1'" ARGS --db ${cli_db} info clip:1)
mogra_cli_test(export_bvh CODE 0 MATCH "wrote .*tiny.bvh" ARGS --db ${cli_db} export take:1 --format bvh --units original -o ${cli_out}/tiny.bvh)
mogra_cli_test(export_csv CODE 0 MATCH "wrote" ARGS --db ${cli_db} export take:1 -f csv -o ${cli_out}/tiny.csv)
mogra_cli_test(export_glb CODE 0 MATCH "wrote" ARGS --db ${cli_db} export take:1 -f gltf -o ${cli_out}/tiny.glb)
mogra_cli_test(export_frames CODE 0 MATCH "frames 1\\.\\.3" ARGS --db ${cli_db} export take:1 -f bvh --frames 1:3 -o ${cli_out}/part.bvh)
mogra_cli_test(export_bad_frames CODE 2 MATCH "--frames expects FIRST:END within \\[0, 3\\], found '2:9'"
               ARGS --db ${cli_db} export take:1 -f bvh --frames 2:9 -o ${cli_out}/x.bvh)
mogra_cli_test(export_bad_format CODE 2 MATCH "xyz" ARGS --db ${cli_db} export take:1 -f xyz -o ${cli_out}/x)
mogra_cli_test(export_bad_units CODE 2 MATCH "--units expects original" ARGS --db ${cli_db} export take:1 -f bvh --units parsecs -o ${cli_out}/x.bvh)
mogra_cli_test(export_unwritable CODE 1 MATCH "cannot write '/proc/x.bvh'" ARGS --db ${cli_db} export take:1 -f bvh -o /proc/x.bvh)
mogra_cli_test(check CODE 0 MATCH "checked 1 take\\(s\\): consistent" ARGS --db ${cli_db} check)
mogra_cli_test(check_json CODE 0 MATCH "\"consistent\": true" ARGS --db ${cli_db} check --json)
set_tests_properties(cli_reimport cli_import_bad_value cli_import_missing cli_takes_table cli_takes_json cli_info
                     cli_export_bvh cli_check PROPERTIES DEPENDS cli_import_setup)
# tiny.bvh is written in mogra's own layout, so its export is byte-identical: same SHA-256.
mogra_cli_test(import_exported CODE 0 MATCH "already imported as take:1" ARGS --db ${cli_db} import ${cli_out}/tiny.bvh)
set_tests_properties(cli_export_bvh PROPERTIES FIXTURES_SETUP cli_exported)
set_tests_properties(cli_import_exported PROPERTIES FIXTURES_REQUIRED "cli_db;cli_exported"
                     DEPENDS "cli_takes_table;cli_takes_json;cli_info;cli_check;cli_check_json")

# Labelling commands, one step after another on their own database.
set(clips_db "${CMAKE_CURRENT_BINARY_DIR}/clips.mogra")
set(previous "")
# mogra_clip_step(NAME CODE n MATCH regex ARGS ...): runs after the previous step. Regexes avoid
# '[': CMake treats an unbalanced bracket in a list element as the start of a bracket argument.
function(mogra_clip_step name)
  cmake_parse_arguments(ARG "" "CODE;MATCH" "ARGS" ${ARGN})
  mogra_cli_test(clips_${name} STANDALONE CODE ${ARG_CODE} MATCH "${ARG_MATCH}" ARGS --db ${clips_db} --who ana ${ARG_ARGS})
  set_tests_properties(cli_clips_${name} PROPERTIES FIXTURES_REQUIRED cli_clips RESOURCE_LOCK cli_clips)
  if(previous)
    set_tests_properties(cli_clips_${name} PROPERTIES DEPENDS ${previous})
  endif()
  set(previous cli_clips_${name} PARENT_SCOPE)
endfunction()
add_test(NAME cli_clips_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${clips_db})
set_tests_properties(cli_clips_setup PROPERTIES FIXTURES_SETUP cli_clips LABELS "unit;cli")
mogra_clip_step(init CODE 0 MATCH "created" ARGS init ${clips_db})
mogra_clip_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/tiny.bvh)
mogra_clip_step(add CODE 0 MATCH "added clip:1  take:1 .0, 2\\) walk proposed \\(version 1\\)" ARGS clip add take:1 0 2 walk --tag t1)
mogra_clip_step(add_out_of_range CODE 1 MATCH "frames .0, 9\\) are not a range inside take:1's 3 frames" ARGS clip add take:1 0 9 walk)
mogra_clip_step(add_bad_ref CODE 2 MATCH "expected take:<id>, found 'clip:1'" ARGS clip add clip:1 0 2 walk)
mogra_clip_step(split CODE 0 MATCH "kept clip:1  take:1 .0, 1\\).*added clip:2  take:1 .1, 2\\)" ARGS clip split clip:1 1)
mogra_clip_step(label CODE 0 MATCH "labelled clip:2 .* run confirmed \\(version 2\\)" ARGS label clip:2 run --confirm)
mogra_clip_step(label_conflict CODE 1 MATCH "clip:2 was changed by someone else \\(it is at version 2, you edited version 1\\)"
                ARGS label clip:2 dash --expect-version 1)
mogra_clip_step(query CODE 0 MATCH "clip:2 +take:1 +1 +2 +1 +run +confirmed.*1 clip\\(s\\)" ARGS query --status confirmed)
mogra_clip_step(query_json CODE 0 MATCH "\"symbol\": \"walk\"" ARGS query --symbol walk --json)
mogra_clip_step(stats CODE 0 MATCH "run +1 +1 +0\\.0.*walk +1 +0.*confirmed fraction: 50\\.0% of 2 clip\\(s\\)" ARGS stats)
mogra_clip_step(log CODE 0 MATCH "ana +label clip:2 run +update clip:2" ARGS log)
mogra_clip_step(undo CODE 0 MATCH "undid 'label clip:2 run' by ana" ARGS undo)
mogra_clip_step(after_undo CODE 0 MATCH "clip:2 +take:1 +1 +2 +1 +walk +proposed" ARGS query)
mogra_clip_step(event CODE 0 MATCH "added event:1 release at take:1 frame 1" ARGS event add take:1 1 release)
mogra_clip_step(has_event CODE 0 MATCH "clip:2.*1 clip\\(s\\)" ARGS query --has-event release)
mogra_clip_step(export_clip CODE 0 MATCH "clip:2 of take:1, frames 1\\.\\.2" ARGS export clip:2 -f bvh -o ${cli_out}/clip2.bvh)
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
mogra_clip_step(labels_good CODE 0 MATCH "applied 2 label row\\(s\\).*0 skipped: overlap a confirmed clip"
                ARGS segment --method labels --file ${CMAKE_CURRENT_BINARY_DIR}/labels_good.csv)
mogra_clip_step(labels_export CODE 0 MATCH "wrote 2 label row\\(s\\)" ARGS labels export ${cli_out}/labels.csv)
# tiny.bvh's legs end in End Sites under LeftLeg: no foot joint, and the message says so.
mogra_clip_step(segment_contacts CODE 1 MATCH "1 take\\(s\\) failed.*take:1 \\(tiny\\): no legs found" ARGS segment --all)
mogra_clip_step(segment_bad_method CODE 2 MATCH "--method: .*not in" ARGS segment --all --method magic)
mogra_clip_step(segment_needs_takes CODE 2 MATCH "give take:<id>… or --all" ARGS segment)
mogra_clip_step(relate_bad CODE 2 MATCH "expected clip:<id> clip:<id>" ARGS relate take:1 clip:1 pass->catch)
mogra_clip_step(relate_no_legs CODE 1 MATCH "no legs found" ARGS relate clip:3 clip:4 pass->catch)
mogra_clip_step(label_usage CODE 2 MATCH "label expects clip:<id> SYMBOL, or --propagate" ARGS label clip:3)
mogra_clip_step(propagate_needs_confirmed CODE 1 MATCH "no confirmed clips to learn from" ARGS label --propagate)
