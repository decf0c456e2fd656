# Two annotators' label tracks and their agreement (issue 15, point 6), one step after another on
# its own database: walker.bvh (90 frames). The default track (ana): walk [0,40) run [40,90);
# bob's own track: walk [0,30) run [30,90). By hand: 80 of 90 frames agree, sum n_k m_k =
# 40·30 + 50·60 = 4200, kappa = (90·80 − 4200) / (8100 − 4200) = 0.769; p_o 0.889, p_e 0.519;
# one boundary each, 40 and 30: matched within 10 frames, not within 9.
set(agreement_db "${CMAKE_CURRENT_BINARY_DIR}/agreement.mogra")
function(mogra_agreement_step name)
  mogra_cli_step(agreement ${name} FIXTURE cli_agreement DB ${agreement_db} ${ARGN})
endfunction()
add_test(NAME cli_agreement_setup COMMAND ${CMAKE_COMMAND} -E rm -rf ${agreement_db})
set_tests_properties(cli_agreement_setup PROPERTIES FIXTURES_SETUP cli_agreement LABELS "unit;cli")
mogra_cli_test(help_agreement STANDALONE CODE 0
               MATCH "Cohen's kappa over frames.*unlabelled frames are a category of their own.*--who.*--take.*--tolerance.*--min-frames.*--confirmed.*--json"
               ARGS agreement --help)
mogra_cli_test(help_track STANDALONE CODE 0 MATCH "--track TEXT +Label track that clip commands read and write"
               ARGS query --help)
mogra_agreement_step(init CODE 0 MATCH "created" ARGS init ${agreement_db})
mogra_agreement_step(import CODE 0 MATCH "imported 1 file" ARGS import ${cli_data}/walker.bvh)
mogra_agreement_step(ana_walk CODE 0 MATCH "added clip:1" ARGS --who ana clip add take:1 0 40 walk --confirm)
mogra_agreement_step(ana_run CODE 0 MATCH "added clip:2" ARGS --who ana clip add take:1 40 90 run --confirm)
mogra_agreement_step(bob_walk CODE 0 MATCH "added clip:3" ARGS --who bob --track bob clip add take:1 0 30 walk --confirm)
mogra_agreement_step(bob_run CODE 0 MATCH "added clip:4" ARGS --who bob clip add take:1 30 90 run --confirm --track bob)
mogra_agreement_step(bob_cannot_edit_ana CODE 1
                     MATCH "clip:1 is on the default track, not on the bob track you edit \\(--track default edits it\\)"
                     ARGS --who bob --track bob label clip:1 jog)
mogra_agreement_step(default_query CODE 0 MATCH "clip:1 .*clip:2 .*2 clip\\(s\\)" NO_MATCH "clip:3" ARGS query)
mogra_agreement_step(bob_query CODE 0 MATCH "clip:3 .*clip:4 .*2 clip\\(s\\)" NO_MATCH "clip:1 " ARGS --track bob query)
mogra_agreement_step(bob_query_json CODE 0 MATCH "\"track\": \"bob\"" ARGS --track bob query --json)
mogra_agreement_step(explicit_default CODE 0 MATCH "symbol +walk \\(confirmed\\).*track +default" ARGS --track default clip show clip:1)
mogra_agreement_step(tracks CODE 0 MATCH "TRACK +CLIPS +CONFIRMED +TAKES.*default +2 +2 +1.*bob +2 +2 +1" ARGS tracks)
mogra_agreement_step(text CODE 0
                     MATCH "A = default and B = bob over 1 take\\(s\\), 90 frames \\(all clips\\).*Cohen's kappa over frames: 0\\.769 \\(observed 0\\.889, chance 0\\.519. 80 of 90 frames agree\\).*category of their own.*\\(unlabelled\\) +0 +0 +0 +undefined.*run +50 +60 +50 +0\\.769.*walk +40 +30 +30 +0\\.769.*kappa undefined for \\(unlabelled\\): both annotators gave every frame one and the same category.*within 10 frames\\): A 1, B 1, matched 1, unmatched A 0, B 0.*mean 10\\.00 frames, p90 10 frames. B - A on average -10\\.00 frames.*disagreements: 1 run\\(s\\), 10 frames.*take:1 +30 +40 +10 +walk +run.*\\?track=default&compare=bob"
                     ARGS agreement --who default --who bob)
mogra_agreement_step(tolerance CODE 0 MATCH "within 9 frames\\): A 1, B 1, matched 0, unmatched A 1, B 1"
                     ARGS agreement --who default --who bob --tolerance 9)
mogra_agreement_step(min_frames CODE 0 MATCH "disagreements: 0 run\\(s\\), 10 frames \\(1 shorter than --min-frames 11 not listed\\)"
                     ARGS agreement --who default --who bob --min-frames 11)
mogra_agreement_step(json CODE 0
                     MATCH "\"a\": \"default\".*\"b\": \"bob\".*\"boundaries\":.*\"matched\": 1.*\"p90_frames\": 10.*\"categories\":.*\"kappa\": null.*\"kappa_undefined\": \"both annotators.*\"symbol\": null.*\"disagreements\":.*\"a\": \"walk\".*\"b\": \"run\".*\"first\": 30.*\"take\": \"take:1\".*\"overall\":.*\"kappa\": 0\\.76923076923"
                     ARGS agreement --who default --who bob --json --take take:1)
mogra_agreement_step(nobody CODE 0
                     MATCH "over 0 take\\(s\\), 0 frames.*left out, labelled by default only: take:1.*kappa over frames: undefined: no frames were compared"
                     ARGS agreement --who default --who carol)
mogra_agreement_step(one_who CODE 2 MATCH "agreement compares two tracks: give --who A --who B \\(found 1\\)" ARGS agreement --who bob)
mogra_agreement_step(same_twice CODE 1 MATCH "agreement compares two different tracks, found bob twice" ARGS agreement --who bob --who bob)
mogra_agreement_step(no_take CODE 1 MATCH "no take:7" ARGS agreement --who default --who bob --take take:7)
mogra_agreement_step(bad_track CODE 2 MATCH "--track: a track \\(an annotator's name\\) is one word, found 'two words'"
                     ARGS --track "two words" query)
mogra_agreement_step(check CODE 0 MATCH "consistent" ARGS check)
mogra_agreement_step(bob_undo CODE 0 MATCH "undid 'clip add take:1 30 90 run'" ARGS --who bob undo)
mogra_agreement_step(after_undo CODE 0 MATCH "disagreements: 2 run\\(s\\), 60 frames.*take:1 +30 +40 +10 +\\(unlabelled\\) +walk.*take:1 +40 +90 +50 +\\(unlabelled\\) +run"
                     ARGS agreement --who bob --who default)
