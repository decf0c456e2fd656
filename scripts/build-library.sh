#!/usr/bin/env bash
# Builds the curated basketball library (issue 6, docs/library.md): a database of the whole
# sample corpus with the clips, events and relations of examples/basketball_library.csv,
# confirmed, then prints the coverage of the grammar's terminals and validates the takes.
#
#   scripts/build-library.sh [DB]        default DB: ./basketball.mogra (must not exist)
#
# Environment: MOGRA (the binary; default build/release/bin/mogra, else `mogra` on PATH),
# MOGRA_SAMPLES (the corpus; default ../shared/mocap). Needs python3 (standard library only)
# to pick the clips to confirm from `mogra query --json`.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
db="${1:-basketball.mogra}"
samples="${MOGRA_SAMPLES:-$here/../shared/mocap}"
labels="$here/examples/basketball_library.csv"
grammar="$here/grammars/basketball.mg"
mogra="${MOGRA:-}"
if [[ -z "$mogra" ]]; then
  if [[ -x "$here/build/release/bin/mogra" ]]; then mogra="$here/build/release/bin/mogra"; else mogra=mogra; fi
fi
export MOGRA_USER="${MOGRA_USER:-build-library}"

"$mogra" init "$db"
# One session for the whole corpus: the label track's pass->catch and screen->push relations pair
# clips of different takes (no two-player capture exists in the corpus), and relations across
# takes need the takes to share a session (the relate rule, db/relations.h). The session says
# what the library does: it stages the corpus as one capture session with one clock.
"$mogra" --db "$db" import --session basketball-library "$samples"
# The label track carries the clips, their events ("events": kind@frame) and relations
# ("relations": kind>row id); `segment --method labels` applies all three as one command.
"$mogra" --db "$db" segment --all --method labels --file "$labels"

# Confirm every clip the label track proposed.
python3 - "$mogra" "$db" <<'PY'
import json, subprocess, sys
mogra, db = sys.argv[1:3]
def run(*args):
    return subprocess.run([mogra, "--db", db, *args], check=True, capture_output=True, text=True).stdout
clips = [c["id"] for c in json.loads(run("query", "--json"))
         if (c["origin"] or "").startswith("labels:") and c["status"] == "proposed"]
print(run("confirm", *[f"clip:{i}" for i in clips]).strip())
PY

"$mogra" --db "$db" stats
# Takes are not whole action strings, so validation reports them; it must not crash.
"$mogra" --db "$db" validate --grammar "$grammar" --all || true
