#!/usr/bin/env bash
# The main flow on the sample corpus: create demo.mogra, import every BVH, list the takes,
# export one take to BVH and glTF, import that glTF file back beside the BVHs, segment the takes
# and propose labels, print the clip statistics, check the basketball grammar and validate the
# takes against it, build the transition index and print one clip's best successors, verify the
# database; then build the curated basketball library and synthesise the Pass and Shoot diagram.
set -euo pipefail

mogra=${MOGRA:-build/release/bin/mogra}
samples=${MOGRA_SAMPLES:-../shared/mocap}
db=${DEMO_DB:-demo.mogra}
out=${DEMO_OUT:-demo-out}

if [[ ! -d "$samples" ]]; then
  echo "demo: no sample corpus at '$samples' (set MOGRA_SAMPLES)" >&2
  exit 1
fi

step() { printf '\n== %s\n' "$*"; }

rm -rf "$db" "$out"
mkdir -p "$out"

step "mogra init $db"
"$mogra" init "$db"

step "mogra --db $db import $samples"
"$mogra" --db "$db" import "$samples"

step "mogra --db $db takes"
"$mogra" --db "$db" takes

# The first CMU-unit take (the CMU-3dsMax walk when the whole corpus is there).
take=$("$mogra" --db "$db" takes --json | python3 -c '
import json, sys
takes = json.load(sys.stdin)
cmu = [t for t in takes if t["unit"] == "cmu"]
print((cmu or takes)[0]["ref"])')

step "mogra --db $db info $take"
"$mogra" --db "$db" info "$take" | head -n 12

step "mogra --db $db export $take --format bvh --units original -o $out/take.bvh"
"$mogra" --db "$db" export "$take" --format bvh --units original -o "$out/take.bvh"

step "mogra --db $db export $take --format gltf -o $out/take.glb"
"$mogra" --db "$db" export "$take" --format gltf -o "$out/take.glb"

# glTF (and FBX) import beside the BVHs (docs/import.md): the take just exported comes back as a
# take of its own, format glb, its joints where the BVH take has them.
step "mogra --db $db import $out/take.glb   (a glTF capture beside the BVHs)"
"$mogra" --db "$db" import "$out/take.glb"
"$mogra" --db "$db" takes --json | python3 -c '
import json, sys
takes = json.load(sys.stdin)
formats = {}
for t in takes:
    formats[t["format"]] = formats.get(t["format"], 0) + 1
print("takes by source format: " + ", ".join("%s %d" % kv for kv in sorted(formats.items())))'

step "mogra --db $db segment --all --method contacts   (locomotion half cycles, rule labels)"
"$mogra" --db "$db" segment --all --method contacts || true   # takes without legs are reported, not fatal

step "mogra --db $db stats"
"$mogra" --db "$db" stats

step "mogra grammar check grammars/basketball.mg   (the paper's Appendix grammar)"
"$mogra" grammar check grammars/basketball.mg

step "mogra validate --grammar grammars/basketball.mg --tree catch dribble dribble shoot"
"$mogra" validate --grammar grammars/basketball.mg --tree catch dribble dribble shoot

step "mogra validate --grammar grammars/basketball.mg --start SA catch dribble hold dribble   (double dribble)"
"$mogra" validate --grammar grammars/basketball.mg --start SA catch dribble hold dribble || true

step "mogra suggest --grammar grammars/basketball.mg --start SA catch dribble"
"$mogra" suggest --grammar grammars/basketball.mg --start SA catch dribble

step "mogra diagram check examples/diagrams/pass_and_shoot.json   (Figure 4: roles, rules, synchs, ball holder)"
"$mogra" diagram check examples/diagrams/pass_and_shoot.json

step "mogra diagram check examples/diagrams/infeasible/backward_in_time.json   (rejected with its reason)"
"$mogra" diagram check examples/diagrams/infeasible/backward_in_time.json || true

step "mogra --db $db confirm --above 0.9   (accept the confident proposals)"
"$mogra" --db "$db" confirm --above 0.9 | tail -n 1

# Each take's confirmed clips are its performer's action string. The corpus is locomotion, so
# takes of walk/run/idle clips are valid attacker strings (SA -> Moves) and the segmenter's
# walk-left/walk-back/dash are not basketball terminals: those takes are reported invalid.
step "mogra --db $db validate --grammar grammars/basketball.mg --all   (first lines and summary)"
"$mogra" --db "$db" validate --grammar grammars/basketball.mg --all > "$out/validate.txt" || true
head -n 8 "$out/validate.txt"
echo "…"
tail -n 1 "$out/validate.txt"

# The locomotion grammar has the segmenter's labels: the same takes against it (make annotate
# uses it on this database).
step "mogra --db $db validate --grammar grammars/locomotion.mg --all   (summary)"
"$mogra" --db "$db" validate --grammar grammars/locomotion.mg --all > "$out/validate-locomotion.txt" || true
tail -n 1 "$out/validate-locomotion.txt"

step "mogra --db $db index   (boundary-pose transition index)"
"$mogra" --db "$db" index

# The first walk clip (any clip when there is none).
clip=$("$mogra" --db "$db" query --json | python3 -c '
import json, sys
clips = json.load(sys.stdin)
walks = [c for c in clips if c.get("symbol") == "walk"]
print((walks or clips)[0]["ref"])')

step "mogra --db $db transitions $clip --k 5"
"$mogra" --db "$db" transitions "$clip" --k 5

step "mogra --db $db check"
"$mogra" --db "$db" check

# Synthesis (issue 6): the curated basketball library (examples/basketball_library.csv), then the
# paper's Pass and Shoot diagram as a four-player scene.
library="$out/basketball.mogra"
step "scripts/build-library.sh $library   (curated clips for the 17 terminals; coverage)"
MOGRA="$mogra" MOGRA_SAMPLES="$samples" scripts/build-library.sh "$library" > "$out/build-library.log"
grep -A 20 '^SYMBOL' "$out/build-library.log" | head -n 20

# Every player acts to the end, the ball is dribbled, passed and shot from the hands, and
# contact_sheet.png shows six moments of the scene from half court and from the sideline.
step "mogra --db $library synth examples/diagrams/pass_and_shoot.json -o $out/pass_and_shoot --seed 1 --chains 2 --until-plausible --preview"
"$mogra" --db "$library" synth examples/diagrams/pass_and_shoot.json -o "$out/pass_and_shoot" --seed 1 --chains 2 \
  --time-limit 20 --until-plausible --preview
ls -l "$out/pass_and_shoot"

# A dribble: Double Team's A1 dribbles to the corner (the ball bounces at each low point of the
# dribbling hand).
step "mogra --db $library synth examples/diagrams/double_team.json -o $out/double_team --seed 1 --chains 2 --until-plausible --preview"
"$mogra" --db "$library" synth examples/diagrams/double_team.json -o "$out/double_team" --seed 1 --chains 2 \
  --time-limit 20 --until-plausible --preview
ls -l "$out/double_team"

ls -l "$out"

# The tactics board (issue 14): the same server as the annotator, on the curated library.
step "the tactics board: draw a play, watch it animated, edit it"
echo "run:  $mogra --db $library annotate --port 8080"
echo "open: http://127.0.0.1:8080/board.html   (the annotator is http://127.0.0.1:8080/)"
echo "(or: make board)"
