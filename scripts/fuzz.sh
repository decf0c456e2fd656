#!/usr/bin/env bash
# Runs the libFuzzer targets (fuzz/) one after the other, each for FUZZ_SECONDS.
#   scripts/fuzz.sh BUILD_DIR [TARGET...]      (make fuzz; make test runs it briefly)
#
# BUILD_DIR is a MOGRA_FUZZ=ON build (make fuzz-build). Per target, under BUILD_DIR/work/:
#   seeds/<target>/    rebuilt each run from fuzz/seed_sources.txt, plus the sample corpus
#                      ($MOGRA_SAMPLES, linked, never copied into the repository)
#   corpus/<target>/   the corpus libFuzzer grows; kept between runs
#   findings/<target>/ crash-*, timeout-*, oom-* inputs
# A finding fails the run (exit 1): reproduce it with BUILD_DIR/bin/mogra_fuzz_<target> FILE,
# fix it, and keep the input under tests/fuzz/<target>/ as its regression test.
# Environment: FUZZ_SECONDS (default 60) per target, FUZZ_NICE (e.g. 19) to run at low priority.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: scripts/fuzz.sh BUILD_DIR [TARGET...]}
shift
build=$(cd "$build" && pwd)
seconds=${FUZZ_SECONDS:-60}
samples=${MOGRA_SAMPLES:-$root/../shared/mocap}
work=$build/work
all_targets=(bvh grammar diagram label_track weights api take_file gltf fbx)
targets=("$@")
[[ $# -gt 0 ]] || targets=("${all_targets[@]}")
nice_prefix=()
[[ -n "${FUZZ_NICE:-}" ]] && nice_prefix=(nice -n "$FUZZ_NICE")
symbolizer=$(command -v llvm-symbolizer-14 || command -v llvm-symbolizer || true)
[[ -n "$symbolizer" ]] && export ASAN_SYMBOLIZER_PATH=$symbolizer
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Larger inputs are cut to this length: BVH seeds are whole takes, and a cut-off take still
# exercises the hierarchy, the frames and the lenient paths.
max_len() {
  case "$1" in
    bvh | fbx) echo 32768 ;;
    grammar) echo 8192 ;;
    *) echo 16384 ;;
  esac
}

seed() {  # target: fill work/seeds/<target>
  local target=$1 dir=$work/seeds/$1 line words pattern
  rm -rf "$dir" && mkdir -p "$dir"
  while read -r line; do
    [[ -z "$line" || "$line" == \#* ]] && continue
    read -ra words <<<"$line"
    [[ "${words[0]}" == "$target" ]] || continue
    for pattern in "${words[@]:1}"; do
      for file in $root/$pattern; do
        [[ -f "$file" ]] && ln -sf "$file" "$dir/$(echo "${file#"$root"/}" | tr / _)"
      done
    done
  done <"$root/fuzz/seed_sources.txt"
  # The sample corpus, sorted so that every run starts from the same seeds (process
  # substitution: a `find | head` pipeline would fail under pipefail when head stops reading).
  [[ -d "$samples" ]] || return 0
  local found=() limit=0 prefix
  case "$target" in
    bvh) mapfile -t found < <(find "$samples" -name '*.bvh' -size -2M | sort); limit=200 ;;
    diagram | label_track | weights) mapfile -t found < <(find "$samples" -name '*.json' -size -64k | sort); limit=50 ;;
  esac
  for file in "${found[@]:0:limit}"; do
    prefix=samples_$(basename "$(dirname "$file")")
    ln -sf "$file" "$dir/${prefix}_$(basename "$file")"
  done
}

failed=()
summary=()
for target in "${targets[@]}"; do
  binary=$build/bin/mogra_fuzz_$target
  [[ -x "$binary" ]] || { echo "fuzz: $binary is missing (make fuzz-build)" >&2; exit 2; }
  seed "$target"
  mkdir -p "$work/corpus/$target" "$work/findings/$target"
  log=$work/$target.log
  echo "fuzz: $target for ${seconds}s ($(ls "$work/seeds/$target" | wc -l) seeds, $(ls "$work/corpus/$target" | wc -l) in corpus)"
  set +e
  "${nice_prefix[@]}" "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len="$(max_len "$target")" -print_final_stats=1 \
    -artifact_prefix="$work/findings/$target/" "$work/corpus/$target" "$work/seeds/$target" >"$log" 2>&1
  code=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  summary+=("$target: $runs runs in ${seconds}s, exit $code")
  if [[ $code -ne 0 ]]; then
    failed+=("$target")
    echo "fuzz: $target FAILED (exit $code); the end of $log:" >&2
    tail -40 "$log" >&2
    ls "$work/findings/$target" >&2 || true
  fi
done
printf 'fuzz: %s\n' "${summary[@]}"
if ((${#failed[@]} > 0)); then
  echo "fuzz: findings in ${failed[*]}: see $work/findings/" >&2
  exit 1
fi
