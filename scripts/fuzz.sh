#!/bin/sh
# Fuzz the scene parser and validator with libFuzzer (issue 6 item 4; docs/hardening.md).
#
#   scripts/fuzz.sh [SECONDS]        default 600 (10 minutes)
#
# Installs clang and libclang-rt-14-dev with apt when missing, builds fuzz/ (toml++ header-only
# and the model/uq/solver/io sources compiled with -fsanitize=fuzzer-no-link,address,undefined)
# into build-fuzz/, seeds a working corpus from fuzz/corpus, ensembles/*.toml and the tests'
# scene files, and runs one job on one worker (the machine has 2 shared cores) for SECONDS.
# Crashes land in build-fuzz/artifacts/. Afterwards the working corpus is merged (-merge=1,
# minimising by coverage) back into fuzz/corpus, which CI replays with the g++ build
# (tests/hardening: "hardening: fuzz corpus replays ...").
#
# Environment: FUZZ_BUILD (default build-fuzz), FUZZ_MAX_LEN (default 4096 bytes), FUZZ_SAVE_LEN,
# FUZZ_NO_MERGE=1 to leave fuzz/corpus alone, FUZZ_JOBS (default 1: one job, one worker),
# FUZZ_KEEP_GOING=1 to carry on after a crash (libFuzzer's fork mode).
set -eu
secs=${1:-600}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-$root/build-fuzz}
maxlen=${FUZZ_MAX_LEN:-4096}
jobs=${FUZZ_JOBS:-1}
# The saved corpus keeps inputs of at most FUZZ_SAVE_LEN bytes (default 512: ~400 files, ~200 KiB,
# 90 % of the edges of a 4 KiB merge) so the repository and the CI replay stay small.
savelen=${FUZZ_SAVE_LEN:-512}

need=""
command -v clang++ >/dev/null 2>&1 || need="$need clang"
# libFuzzer's runtime (libclang_rt.fuzzer-x86_64.a) comes with libclang-rt-14-dev on Debian 12.
ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1 || need="$need libclang-rt-14-dev"
if [ -n "$need" ]; then
  echo "fuzz.sh: installing$need" >&2
  if [ "$(id -u)" -ne 0 ]; then echo "fuzz.sh: need root for apt-get install$need" >&2; exit 1; fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $need
fi

cmake -S "$root/fuzz" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j2 --target scene_fuzz

work=$build/corpus
mkdir -p "$work" "$build/artifacts" "$build/seeds"
# Seeds: every scene the project ships or tests with (plain scene files are valid inputs).
for f in "$root"/ensembles/*.toml "$root"/tests/*/data/* "$root"/tests/*/scenes/*.toml \
         "$root"/tests/hardening/scenes/*.toml "$root"/tests/hardening/regressions/*; do
  [ -f "$f" ] && cp "$f" "$build/seeds/$(echo "$f" | sed "s|$root/||; s|/|_|g")"
done
dict=$build/scene.dict
cp "$root/fuzz/scene.dict" "$dict"
# Every key the parser documents, as dictionary words (docs/scenes.md tables: | `key` | ...).
sed -n 's/^| `\([A-Za-z0-9_]*\)` |.*/"\1"/p' "$root/docs/scenes.md" | sort -u >>"$dict"

echo "fuzz.sh: fuzzing for $secs s (jobs=$jobs), corpus $work, crashes in $build/artifacts" >&2
set +e
common="-max_len=$maxlen -dict=$dict -timeout=10 -rss_limit_mb=2048 -artifact_prefix=$build/artifacts/ -print_final_stats=1"
if [ "${FUZZ_KEEP_GOING:-0}" = 1 ]; then
  # Fork mode: one worker process at a time, restarted after a crash, so one campaign finds
  # more than the first bug (every crash input is still written to artifacts/).
  "$build/scene_fuzz" $common -max_total_time="$secs" -fork="$jobs" -ignore_crashes=1 -ignore_ooms=1 \
    -ignore_timeouts=1 "$work" "$root/fuzz/corpus" "$build/seeds"
elif [ "$jobs" -gt 1 ]; then
  # -jobs/-workers (libFuzzer writes each job's output to fuzz-JOB.log in the current folder).
  "$build/scene_fuzz" $common -max_total_time="$secs" -jobs="$jobs" -workers="$jobs" \
    "$work" "$root/fuzz/corpus" "$build/seeds"
else
  # One job on one worker: the plain in-process loop (stops at the first crash).
  "$build/scene_fuzz" $common -max_total_time="$secs" "$work" "$root/fuzz/corpus" "$build/seeds"
fi
rc=$?
set -e
if [ "${FUZZ_NO_MERGE:-0}" != 1 ]; then
  # Minimise: keep only inputs that add coverage, into a fresh fuzz/corpus.
  new=$build/corpus.min
  rm -rf "$new"; mkdir -p "$new"
  "$build/scene_fuzz" -merge=1 -max_len="$savelen" "$new" "$root/fuzz/corpus" "$work" "$build/seeds" 2>"$build/merge.log" || {
    echo "fuzz.sh: merge failed (see $build/merge.log)" >&2; exit 1; }
  rm -rf "$root/fuzz/corpus"; mv "$new" "$root/fuzz/corpus"
  echo "fuzz.sh: fuzz/corpus: $(ls "$root/fuzz/corpus" | wc -l) files, $(du -sk "$root/fuzz/corpus" | cut -f1) KiB" >&2
fi
ls "$build/artifacts" | grep -q . && echo "fuzz.sh: crash inputs in $build/artifacts:" >&2 && ls "$build/artifacts" >&2
exit $rc
