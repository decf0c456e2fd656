#!/usr/bin/env bash
# Builds the curated basketball library (issue 6, docs/library.md): a database of the whole
# sample corpus with the clips, events and relations of examples/basketball_library.csv,
# confirmed, then prints the coverage of the grammar's terminals and validates the takes.
#
#   scripts/build-library.sh [DB]        default DB: ./basketball.mogra (must not exist)
#
# Environment: MOGRA (the binary; default build/release/bin/mogra, else `mogra` on PATH),
# MOGRA_SAMPLES (the corpus; default ../shared/mocap). Needs python3 (standard library only)
# to read the label file's events and relations columns.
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
"$mogra" --db "$db" import "$samples"
"$mogra" --db "$db" segment --all --method labels --file "$labels"

# Confirm every clip the label track proposed, then add its events and relations.
python3 - "$mogra" "$db" "$labels" <<'PY'
import csv, json, subprocess, sys
mogra, db, labels = sys.argv[1:4]
def run(*args):
    return subprocess.run([mogra, "--db", db, *args], check=True, capture_output=True, text=True).stdout
takes = {t["name"]: t["id"] for t in json.loads(run("takes", "--json"))}
clips = {(c["take"], c["first"], c["end"]): c["id"] for c in json.loads(run("query", "--json"))
         if c["origin"].startswith("labels:") and c["status"] == "proposed"}
run("confirm", *[f"clip:{i}" for i in clips.values()])
lines = [l for l in open(labels, encoding="utf-8") if not l.lstrip().startswith("#")]
rows = list(csv.DictReader(lines))
by_id = {}
events = relations = 0
for row in rows:
    take = takes[row["take"]]
    clip = clips[(take, int(row["first"]), int(row["end"]))]
    by_id[row["id"]] = clip
    for event in filter(None, (row.get("events") or "").split(";")):
        kind, frame = event.split("@")
        run("event", "add", f"take:{take}", frame, kind)
        events += 1
for row in rows:
    for relation in filter(None, (row.get("relations") or "").split(";")):
        kind, partner = relation.rsplit(">", 1)
        print(run("relate", f"clip:{by_id[row['id']]}", f"clip:{by_id[partner]}", kind).strip())
        relations += 1
print(f"confirmed {len(clips)} clip(s); added {events} event(s) and {relations} relation(s)")
PY

"$mogra" --db "$db" stats
# Takes are not whole action strings, so validation reports them; it must not crash.
"$mogra" --db "$db" validate --grammar "$grammar" --all || true
