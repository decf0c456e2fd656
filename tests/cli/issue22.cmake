# Issue 22: what a new user meets in the first hour, through the real `mogra`, one step after
# another on its own database (walker.bvh: 90 frames with legs, so segmenters and relations run).
# Steps name the item they test. Regexes avoid '[' (CMake list brackets): '.' stands for it.
set(i22_db "${CMAKE_CURRENT_BINARY_DIR}/i22.mogra")
set(i22_out "${CMAKE_CURRENT_BINARY_DIR}/i22-out")
# mogra_i22_step(NAME CODE n MATCH regex [NO_MATCH regex] ARGS ...): no --db is added, so each
# step puts it where it likes (item 10).
function(mogra_i22_step name)
  mogra_cli_step(i22 ${name} FIXTURE cli_i22 ${ARGN})
endfunction()
add_test(NAME cli_i22_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${i22_db} ${i22_out})
set_tests_properties(cli_i22_setup PROPERTIES FIXTURES_SETUP cli_i22 LABELS "unit;cli")

mogra_i22_step(init CODE 0 MATCH "created" ARGS init ${i22_db})
mogra_i22_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/walker.bvh --performer Ana --db ${i22_db})
# 15: no throughput line when nothing was imported.
mogra_i22_step(reimport CODE 0 MATCH "already imported as take:1.*1 unchanged, 0 failed" NO_MATCH "MB/s"
               ARGS import ${cli_data}/walker.bvh --db ${i22_db})
# 10: global options after the subcommand; 15: fps rounded (1 / 0.0333333 s is 30.00003…).
mogra_i22_step(takes_db_after CODE 0 MATCH "\"fps\": 30\\.0," ARGS takes --json --db ${i22_db})
# 15: a take's number works wherever a take is named.
mogra_i22_step(info_number CODE 0 MATCH "take:1  walker" ARGS info 1 --db ${i22_db})

# 7 and 12: two proposals and a confirmed clip, then the speed segmenter over them.
mogra_i22_step(add_p1 CODE 0 MATCH "added clip:1" ARGS --db ${i22_db} clip add take:1 0 45 walk)
mogra_i22_step(add_p2 CODE 0 MATCH "added clip:2" ARGS --db ${i22_db} clip add take:1 45 60 walk)
mogra_i22_step(add_c CODE 0 MATCH "added clip:3 .* walk confirmed" ARGS --db ${i22_db} clip add take:1 60 90 walk --confirm)
mogra_i22_step(segment_keeps CODE 0
  MATCH "3 clip\\(s\\) added, 1 earlier proposal\\(s\\) replaced, 1 kept where the new clips do not cover them \\(--replace removes them\\), 1 confirmed clip\\(s\\) kept \\(2 new clip\\(s\\) skipped"
  ARGS --db ${i22_db} segment take:1 --method speed)
mogra_i22_step(kept_p2 CODE 0 MATCH "clip:2 +take:1 +45 +60 +15 +walk +proposed" ARGS --db ${i22_db} query --take take:1)
# 12: the whole command is one batch, and one undo reverts it.
mogra_i22_step(one_batch CODE 0 MATCH "\"batch\": 4,.*\"command\": \"segment take:1 --method speed\"" NO_MATCH "\"batch\": 5"
  ARGS --db ${i22_db} log --json)
mogra_i22_step(undo_segment CODE 0 MATCH "undid 'segment take:1 --method speed' by .* \\(4 row\\(s\\) restored\\)" ARGS --db ${i22_db} undo)
mogra_i22_step(replace CODE 0 MATCH "3 clip\\(s\\) added, 2 earlier proposal\\(s\\) replaced, 1 confirmed"
  ARGS --db ${i22_db} segment take:1 --method speed --replace)

# 4: clips are found by their take's performer, and say so.
mogra_i22_step(performer CODE 0 MATCH "\"performer\": \"Ana\",.*\"performer_from\": \"take\""
  ARGS --db ${i22_db} query --performer Ana --json)
mogra_i22_step(performer_typo CODE 0 MATCH "0 clip\\(s\\).*no clip has performer 'Anna' \\(did you mean Ana\\?\\)"
  ARGS --db ${i22_db} query --performer Anna)

# 11: typos.
mogra_i22_step(label_typo CODE 0
  MATCH "labelled clip:7 .*walkk confirmed.*warning: 'walkk' is not a terminal of .*basketball.mg nor the symbol of any confirmed clip \\(did you mean walk\\?\\)"
  ARGS --db ${i22_db} label clip:7 walkk --confirm --who bob)
mogra_i22_step(label_known CODE 0 MATCH "labelled clip:8" NO_MATCH "warning" ARGS --db ${i22_db} label clip:8 walk --who bob)
mogra_i22_step(query_symbol_typo CODE 0 MATCH "0 clip\\(s\\).*no clip has symbol 'wlak' \\(did you mean walk\\?\\)"
  ARGS --db ${i22_db} query --symbol wlak)
mogra_i22_step(query_no_take CODE 1 MATCH "no take:9 in" ARGS --db ${i22_db} query --take take:9)

# 21: undo is per author: bob's latest, not root's; carol has nothing to undo.
mogra_i22_step(log_who CODE 0 MATCH "bob +label clip:8 walk " ARGS log --db ${i22_db})
mogra_i22_step(undo_nobody CODE 1 MATCH "nothing of carol's to undo \\(--anyone" ARGS undo --db ${i22_db} --who carol)
mogra_i22_step(undo_bob CODE 0 MATCH "undid 'label clip:8 walk' by bob" ARGS undo --db ${i22_db} --who bob)

# 6: confirming twice says what happened.
mogra_i22_step(confirm CODE 0 MATCH "confirmed 1 clip\\(s\\)" ARGS --db ${i22_db} confirm clip:8)
mogra_i22_step(confirm_again CODE 0 MATCH "nothing to confirm: clip:8 was already confirmed \\(unchanged\\)"
  ARGS --db ${i22_db} confirm clip:8)
mogra_i22_step(confirm_no_batch CODE 0 MATCH "\"command\": \"confirm clip:8\"" NO_MATCH "\"command\": \"confirm clip:8\".*\"command\": \"confirm clip:8\""
  ARGS --db ${i22_db} log --json --limit 2)

# 9 and 13: events, once each, listed, edited and removed; frames past the end said plainly.
mogra_i22_step(event_add CODE 0 MATCH "added event:1 release at take:1 frame 10" ARGS --db ${i22_db} event add take:1 10 release)
mogra_i22_step(event_twice CODE 1 MATCH "take:1 already has a release event at frame 10 \\(event:1\\)"
  ARGS --db ${i22_db} event add take:1 10 release)
mogra_i22_step(event_past_end CODE 1 MATCH "frame 9999 is past the end of take:1 \\(90 frames\\)"
  ARGS --db ${i22_db} event add take:1 9999 release)
mogra_i22_step(event_list CODE 0 MATCH "EVENT +TAKE +FRAME +KIND.*event:1 +take:1 +10 +release +manual +1.*1 event\\(s\\)"
  ARGS --db ${i22_db} event list take:1)
mogra_i22_step(event_list_json CODE 0 MATCH "\"ref\": \"event:1\"" ARGS --db ${i22_db} event list --kind release --json)
mogra_i22_step(event_edit CODE 0 MATCH "edited event:1 catch at take:1 frame 12 \\(version 2\\)"
  ARGS --db ${i22_db} event edit event:1 --kind catch --frame 12)
mogra_i22_step(event_rm CODE 0 MATCH "removed event:1 catch at take:1 frame 12" ARGS --db ${i22_db} event remove event:1)
mogra_i22_step(event_gone CODE 0 MATCH "0 event\\(s\\)" ARGS --db ${i22_db} event list)
mogra_i22_step(event_again CODE 0 MATCH "added event:2 release at take:1 frame 30" ARGS --db ${i22_db} event add take:1 30 release)

# 5 and 9: relations: never a clip with itself (in words), never twice.
mogra_i22_step(relate_self CODE 1 MATCH "clip:7 cannot be related to itself" NO_MATCH "constraint|query failed"
  ARGS --db ${i22_db} relate clip:7 clip:7 pass->catch)
mogra_i22_step(relate CODE 0 MATCH "relation:1 pass->catch clip:8 \\(frame 30\\) -> clip:9 \\(frame 37\\)" NO_MATCH "-0\\.0"
  ARGS --db ${i22_db} relate clip:8 clip:9 pass->catch)
mogra_i22_step(relate_twice CODE 1 MATCH "clip:8 and clip:9 are already related by pass->catch \\(relation:1\\)"
  ARGS --db ${i22_db} relate clip:8 clip:9 pass->catch)
mogra_i22_step(relate_help CODE 0 MATCH "first event that is not a foot contact or lift" ARGS relate --help)

# 15: clip show for people, --json for scripts.
mogra_i22_step(clip_show CODE 0 MATCH "clip:8  take:1 \\(walker\\)  frames .22, 37\\): 15 frames.*symbol +run \\(confirmed, confidence 1.00\\).*performer +Ana \\(the take's\\).*events \\(1\\).*release.*relations \\(1\\)"
  ARGS --db ${i22_db} clip show clip:8)
mogra_i22_step(clip_show_json CODE 0 MATCH "\"events\": .*\"relations\": " ARGS --db ${i22_db} clip show clip:8 --json)

# 8: labels export says its format, refuses to guess, and applying it back changes nothing.
mogra_i22_step(labels_export CODE 0 MATCH "wrote 4 label row\\(s\\) to .*i22.csv as CSV: .* 1 event\\(s\\) and 1 relation\\(s\\)"
  ARGS --db ${i22_db} labels export ${i22_out}/i22.csv --parents)
mogra_i22_step(labels_export_txt CODE 2 MATCH "cannot tell the format of '.*i22.txt' from its name" ARGS --db ${i22_db} labels export ${i22_out}/i22.txt)
mogra_i22_step(labels_export_clash CODE 2 MATCH "--format csv does not fit '.*x.json'"
  ARGS --db ${i22_db} labels export ${i22_out}/x.json --format csv)
mogra_i22_step(labels_apply_back CODE 0
  MATCH "0 clip\\(s\\) added, 4 already there, 0 earlier proposal\\(s\\) replaced.*events: 0 added, 1 already there; relations: 0 added, 1 already there"
  ARGS --db ${i22_db} segment --method labels --file ${i22_out}/i22.csv)
mogra_i22_step(labels_apply_no_batch CODE 0 MATCH "relate clip:8 clip:9" NO_MATCH "--method labels" ARGS --db ${i22_db} log --limit 1)

# 14: output paths and hints.
mogra_i22_step(export_folder CODE 2 MATCH "'.*i22-out/' is a folder, not a file name" ARGS --db ${i22_db} export 1 -o ${i22_out}/)
mogra_i22_step(export_no_parent CODE 1 MATCH "the folder '.*i22-out/nope' does not exist \\(create it, or pass --parents\\)"
  ARGS --db ${i22_db} export 1 -o ${i22_out}/nope/x.bvh)
mogra_i22_step(export_gltf CODE 0 MATCH "wrote .*walk.gltf \\(take:1, frames .0, 90\\), glTF text, buffer embedded\\)"
  ARGS --db ${i22_db} export 1 -f gltf -o ${i22_out}/walk.gltf)
mogra_i22_step(export_clash CODE 2 MATCH "--format bvh does not fit '.*walk.glb'" ARGS --db ${i22_db} export 1 -f bvh -o ${i22_out}/walk.glb)
mogra_i22_step(db_not_a_database CODE 1 MATCH "no mogra database at '.*data': the folder holds other files" NO_MATCH "run 'mogra init"
  ARGS --db ${cli_data} takes)
add_test(NAME cli_i22_gltf_is_text COMMAND ${CMAKE_COMMAND} -DFILE=${i22_out}/walk.gltf -P ${CMAKE_CURRENT_SOURCE_DIR}/gltf_text_check.cmake)
set_tests_properties(cli_i22_gltf_is_text PROPERTIES LABELS "unit;cli" FIXTURES_REQUIRED cli_i22 RESOURCE_LOCK cli_i22
                     DEPENDS cli_i22_export_gltf)
# 14: with no $USER, edits are signed with the login name.
execute_process(COMMAND id -un OUTPUT_VARIABLE login OUTPUT_STRIP_TRAILING_WHITESPACE)
add_test(NAME cli_i22_login_name
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${CMAKE_COMMAND}|-E|env|--unset=USER|--unset=MOGRA_USER|$<TARGET_FILE:mogra>|--db|${i22_db}|clip|add|take:1|0|5|idle"
                 -DEXPECT_CODE=0 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
add_test(NAME cli_i22_login_name_logged
         COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:mogra>|--db|${i22_db}|log|--limit|1" -DEXPECT_CODE=0
                 "-DEXPECT_MATCH=${login} +clip add take:1 0 5 idle" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
set_tests_properties(cli_i22_login_name cli_i22_login_name_logged PROPERTIES LABELS "unit;cli" FIXTURES_REQUIRED cli_i22
                     RESOURCE_LOCK cli_i22 ENVIRONMENT "MOGRA_DB=")
set_tests_properties(cli_i22_login_name PROPERTIES DEPENDS cli_i22_gltf_is_text)
set_tests_properties(cli_i22_login_name_logged PROPERTIES DEPENDS cli_i22_login_name)

# Issue 12: the session rule of relations is the library's, so `mogra relate` refuses clips of
# takes that were not captured together (the annotator and label tracks refuse them too).
set(i12_db "${CMAKE_CURRENT_BINARY_DIR}/i12-relate.mogra")
function(mogra_i12_step name)
  mogra_cli_step(i12 ${name} ${ARGN})
endfunction()
add_test(NAME cli_i12_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${i12_db})
set_tests_properties(cli_i12_setup PROPERTIES LABELS "unit;cli" RESOURCE_LOCK cli_i12)
set_property(GLOBAL PROPERTY MOGRA_CLI_CHAIN_i12 cli_i12_setup)  # the first step runs after the setup
mogra_i12_step(init CODE 0 MATCH "created" ARGS init ${i12_db})
mogra_i12_step(import_a CODE 0 MATCH "imported 1 file" ARGS --db ${i12_db} import ${cli_data}/walker.bvh --session court)
mogra_i12_step(import_b CODE 0 MATCH "imported 1 file" ARGS --db ${i12_db} import ${cli_data}/tiny.bvh)
mogra_i12_step(clip_a CODE 0 MATCH "added clip:1" ARGS --db ${i12_db} clip add take:1 0 45 pass)
mogra_i12_step(clip_b CODE 0 MATCH "added clip:2" ARGS --db ${i12_db} clip add take:2 0 2 catch)
mogra_i12_step(relate_across CODE 1
  MATCH "clips of different takes must belong to one session: clip:1 is in take:1 \\(session 'court'\\), clip:2 in take:2 \\(no session\\)"
  ARGS --db ${i12_db} relate clip:1 clip:2 pass->catch)
mogra_i12_step(nothing_stored CODE 0 MATCH "relations \\(0\\)|relations: none|\"relations\": \\[\\]" ARGS --db ${i12_db} clip show clip:1 --json)
