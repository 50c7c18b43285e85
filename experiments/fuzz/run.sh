#!/usr/bin/env bash
# libFuzzer on every file reader (src/fuzzing.rs; targets in fuzz/fuzz_targets/), nightly +
# cargo-fuzz (`cargo install cargo-fuzz`), each target RUNS executions (default 1 000 000)
# from its committed seeds (fuzz/corpus/<t>/), new inputs kept in fuzz/corpus_run/<t>/.
# An allocation over 1 GiB or RSS over 2 GiB counts as a crash (a count read from a file that
# the file cannot hold). Writes the table to experiments/fuzz/results.md (the rows of the
# targets run now replace theirs; the others are kept); a crash leaves its input under
# fuzz/artifacts/<t>/. Built without a sanitizer by default (src/ is safe Rust,
# `#![forbid(unsafe_code)]`; debug assertions, overflow checks included, stay on): set
# FUZZ_SANITIZER=address for ASan, about 2× slower. The readers' input files go to
# /dev/shm when it exists (TMPDIR), not to disk.
#
#   experiments/fuzz/run.sh [RUNS] [TARGET ...]
set -uo pipefail
cd "$(dirname "$0")/../.."
runs="${1:-1000000}"; shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=($(ls fuzz/fuzz_targets | sed 's/\.rs$//'))
fi
san="${FUZZ_SANITIZER:-none}"
if [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
cargo +nightly fuzz build -O -s "$san" >/dev/null
out=experiments/fuzz/results.md
tmp="$(mktemp)"
echo "| target | executions | seconds | crashes | corpus after | sanitizer |" > "$tmp"
echo "|---|---|---|---|---|---|" >> "$tmp"
if [ -f "$out" ]; then
  # keep the rows of targets not run now
  grep -E '^\| [a-z]+ \| [0-9?]' "$out" | while read -r line; do
    t=$(echo "$line" | awk -F'|' '{gsub(/ /, "", $2); print $2}')
    keep=1
    for x in "${targets[@]}"; do [ "$x" = "$t" ] && keep=0; done
    [ $keep = 1 ] && echo "$line" >> "$tmp"
  done
fi
for t in "${targets[@]}"; do
  mkdir -p "fuzz/corpus_run/$t"
  log="$(mktemp)"
  cargo +nightly fuzz run -O -s "$san" "$t" "fuzz/corpus_run/$t" "fuzz/corpus/$t" -- \
    -runs="$runs" -max_len=65536 -malloc_limit_mb=1024 -rss_limit_mb=2048 -print_final_stats=1 >"$log" 2>&1
  rc=$?
  done_line=$(grep -E '^Done [0-9]+ runs' "$log" | tail -1)
  execs=$(echo "$done_line" | sed -E 's/Done ([0-9]+) runs.*/\1/')
  secs=$(echo "$done_line" | sed -E 's/.* in ([0-9]+) second.*/\1/')
  crashes=0
  if [ $rc -ne 0 ] || grep -qE 'ERROR: libFuzzer|==ERROR|panicked' "$log"; then crashes=1; cp "$log" "experiments/fuzz/crash_$t.log"; fi
  n=$(ls "fuzz/corpus_run/$t" | wc -l)
  echo "| $t | ${execs:-?} | ${secs:-?} | $crashes | $n | $san |" | tee -a "$tmp"
  rm -f "$log"
done
{ head -2 "$tmp"; tail -n +3 "$tmp" | sort; } > "$out"
rm -f "$tmp"
cat "$out"
