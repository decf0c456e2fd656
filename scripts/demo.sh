#!/usr/bin/env bash
# The main flow on the sample corpus: create demo.mogra, import every BVH, list the takes,
# export one take to BVH and glTF, segment the takes and propose labels, print the clip
# statistics, build the transition index and print one clip's best successors, verify the database.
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

step "mogra --db $db segment --all --method contacts   (locomotion half cycles, rule labels)"
"$mogra" --db "$db" segment --all --method contacts || true   # takes without legs are reported, not fatal

step "mogra --db $db stats"
"$mogra" --db "$db" stats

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

ls -l "$out"
