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
