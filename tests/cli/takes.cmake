# Takes at scale (issue 15): `mogra takes` filters by status, searches, groups, pages, and
# `mogra takes meta` sets a session's metadata from a CSV, all rows or none, with file:line errors.
# One step after another on its own database. Regexes avoid '[' (CMake list brackets).
set(tk_db "${CMAKE_CURRENT_BINARY_DIR}/takes.mogra")
set(tk_data "${cli_data}/takes_meta")
function(mogra_takes_step name)
  mogra_cli_step(tk ${name} FIXTURE cli_tk DB ${tk_db} ${ARGN})
endfunction()
add_test(NAME cli_tk_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${tk_db})
set_tests_properties(cli_tk_setup PROPERTIES FIXTURES_SETUP cli_tk LABELS "unit;cli")

mogra_takes_step(init CODE 0 MATCH "created" ARGS init)
mogra_takes_step(import CODE 0 MATCH "imported 2 file" ARGS import ${cli_data}/walker.bvh ${cli_data}/tiny.bvh)
mogra_takes_step(unlabelled CODE 0 MATCH "2 take\\(s\\); of those searched: 2 unlabelled, 0 proposed, 0 confirmed"
  ARGS takes --status unlabelled)
# A bad date and a missing take: every problem named, nothing written.
mogra_takes_step(meta_bad CODE 1
  MATCH "bad.csv:3:11: expected a date YYYY-MM-DD \\(a calendar day\\), found '2026-12-32'.*bad.csv:4:1: expected an existing take, found 'take:9'.*2 problem\\(s\\) in 3 row\\(s\\); nothing was written"
  ARGS takes meta ${tk_data}/bad.csv)
mogra_takes_step(meta_bad_wrote_nothing CODE 0 MATCH "take:1 +walker .* - +- +- +unlabelled" ARGS takes)
mogra_takes_step(meta_dry CODE 0 MATCH "take:1 walker  session: - -> S1.*2 take\\(s\\) named, 2 changed \\(6 field\\(s\\)\\); dry run, nothing written"
  ARGS takes meta ${tk_data}/session.csv --dry-run)
mogra_takes_step(meta CODE 0 MATCH "2 take\\(s\\) named, 2 changed \\(6 field\\(s\\)\\)" NO_MATCH "dry run"
  ARGS takes meta ${tk_data}/session.csv)
mogra_takes_step(meta_again CODE 0 MATCH "\"takes\": 2,.*\"takes_changed\": 0,.*\"written\": false" ARGS takes meta ${tk_data}/session.csv --json)
mogra_takes_step(json CODE 0 MATCH "\"date\": \"2026-12-01\",.*\"performer\": \"Ana\",.*\"session\": \"S1\",.*\"status\": \"unlabelled\""
  ARGS takes --session S1 --performer Ana --json)
# A confirmed clip the basketball grammar does not accept (wave is none of its terminals): the
# take is confirmed and invalid.
mogra_takes_step(clip CODE 0 MATCH "added clip:1" ARGS clip add take:1 0 30 wave --confirm)
mogra_takes_step(invalid CODE 0 MATCH "take:1 +walker .*confirmed, invalid +1/1.*1 take\\(s\\)" NO_MATCH "tiny"
  ARGS takes --status invalid)
mogra_takes_step(search CODE 0 MATCH "take:2 +tiny.*1 take\\(s\\); of those searched: 1 unlabelled" ARGS takes -q "TINY bo")
mogra_takes_step(groups CODE 0 MATCH "S1 +Ana +1 +0 +0 +1.*S1 +Bo +1 +1 +0 +0.*2 group\\(s\\)" ARGS takes --groups)
mogra_takes_step(page CODE 0 MATCH "1 of 2 take\\(s\\) \\(from 1\\)" ARGS takes --sort -name --offset 1 --limit 1)
mogra_takes_step(bad_status CODE 2 MATCH "unknown take status 'done'" ARGS takes --status done)
mogra_takes_step(bad_sort CODE 2 MATCH "unknown --sort 'colour'" ARGS takes --sort colour)
mogra_takes_step(meta_help CODE 0 MATCH "header: take or.*--dry-run" ARGS takes meta --help)
