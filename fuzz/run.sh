#!/usr/bin/env bash
# Runs every fuzz target (or those in $TARGETS) for a bounded time or number of runs, on the
# stable toolchain (no sanitizer), and fails if any target finds a crash, a hang or a leak.
#
#   fuzz/run.sh              # 30 s per target
#   fuzz/run.sh 600          # 600 s per target
#   fuzz/run.sh -runs=100000 # 100000 inputs per target
#   TARGETS="hidden_fk certify_boxes" fuzz/run.sh 60
#
# The committed seeds (fuzz/seeds/<target>/) are read together with the working corpus
# (fuzz/corpus/<target>/, git-ignored, where new inputs go); crashes land in
# fuzz/artifacts/<target>/. Extra libFuzzer flags may be given in $FUZZ_FLAGS.
set -euo pipefail
cd "$(dirname "$0")"

limit="${1:-30}"
case "$limit" in
  -runs=*) bound="$limit" ;;
  *[!0-9]* | "") echo "usage: $0 [SECONDS_PER_TARGET|-runs=N]" >&2; exit 2 ;;
  *) bound="-max_total_time=$limit" ;;
esac
targets="${TARGETS:-robot_file batch_line parse_args hidden_fk certify_boxes poly_roots}"

if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "cargo-fuzz is not installed: cargo install --locked cargo-fuzz" >&2
  exit 2
fi

# One build for all targets (-s none: no sanitizer, works on stable; debug assertions on).
cargo fuzz build -s none

failed=()
for t in $targets; do
  mkdir -p "corpus/$t" "artifacts/$t"
  echo "== fuzz $t ($bound)"
  # -timeout: an input taking over 10 s is a hang; -rss_limit_mb / -malloc_limit_mb: a leak or
  # runaway allocation. -max_len bounds the input (robot files are about 1 kB).
  log="artifacts/$t/last-run.log"
  set +e
  # shellcheck disable=SC2086
  cargo fuzz run -s none "$t" "corpus/$t" "seeds/$t" -- \
    "$bound" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 ${FUZZ_FLAGS:-} >"$log" 2>&1
  rc=$?
  set -e
  grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb' "$log" || true
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    grep -E 'panicked|ERROR|SUMMARY|Test unit written|Base64' "$log" || tail -n 30 "$log"
    echo "!! $t FAILED (exit $rc): fuzz/artifacts/$t/, log $log"
    echo "   reproduce: cd fuzz && cargo fuzz run -s none $t artifacts/$t/<crash-file>"
  fi
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzing found problems in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzzing: no crash, hang or leak in: $targets"
