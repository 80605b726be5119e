#!/bin/bash
# Faults during a 2-rank `tribomc run` (issue 6 item 2; docs/hardening.md).
#
#   faults.sh TRIBOMC SCENE WORKDIR MODE
#
# MODE disk-create  the "disk" (ulimit -f on the ranks, SIGXFSZ ignored so a write past the limit
#                   fails with EFBIG instead of killing the rank) is full while the result file is
#                   being created;
# MODE disk-finish  it fills up after the rows, during the final serial phase (reasons, /summary);
# MODE disk-events  it fills up while the rows are computed, with the ranks' event staging files
#                   (outputs.events on, long horizons: the logs outgrow the result file);
# MODE vanished     the output folder is removed while the rows are being computed;
# MODE one-rank     a bad --set on one rank only (MPMD launch): that rank's message is printed
#                   once, marked with its rank, and the job ends with exit 2.
#
# Each must end the run with a non-zero exit (not a signal), a message on stderr that names the
# output file and the cause; for a full disk, after space is freed, `--resume` must finish the
# file (exit 0, complete = 1) with /inputs and /samples bit-identical to an undisturbed run.
#
# Every check is strict now (the last gaps closed with src/ensemble/run.cpp ec43d39). known()
# stays for a new gap: it reports XFAIL with the file to fix; HARDENING_STRICT=1 makes it fail.
set -uo pipefail
bin=$1 scene=$2 dir=$3 mode=$4
here=$(cd "$(dirname "$0")" && pwd)
cmp_h5=$here/../ensemble/compare_h5.py
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
fails=0 xfails=0
ok()    { echo "ok    $*"; }
fail()  { echo "FAIL  $*"; fails=$((fails + 1)); }
# known GAP-TEXT: a check that is expected to fail today (its fix is named in GAP-TEXT).
known() { if [ "${HARDENING_STRICT:-0}" = 1 ]; then fail "$1"; else echo "XFAIL $1"; xfails=$((xfails + 1)); fi; }
finish() {
  echo "$mode: $fails failed, $xfails known gaps (xfail)"
  [ "$fails" -eq 0 ]
  exit $?
}

# A limited run: the ranks (not mpirun, whose PMIx shared memory needs the disk) get the file
# size limit; `trap '' XFSZ` survives exec, so the limit turns into failing writes.
run_limited() {  # KiB OUT [ARGS...]
  local kib=$1 out=$2
  shift 2
  mpirun -q -n 2 bash -c "trap '' XFSZ; ulimit -f $kib; exec \"\$0\" \"\$@\"" \
    "$bin" run "$scene" --out "$out" --quiet "$@"
}
h5attr() { /usr/bin/python3 -c "import h5py,sys; print(int(h5py.File(sys.argv[1],'r').attrs[sys.argv[2]]))" "$@" 2>/dev/null; }

# disk-events: 600 samples to tau = 400, ~400 events each: each rank stages ~3 MB of event logs
# beside a result file of well under 1 MB as created.
extra=()
[ "$mode" = disk-events ] && extra=(--set outputs.events=true --set solver.horizon=400 --set design.samples=600)
case $mode in
disk-create | disk-finish | disk-events)
  mpirun -q -n 2 "$bin" run "$scene" --out ref.h5 --quiet "${extra[@]}" || { fail "reference run"; finish; }
  size=$(stat -c %s ref.h5)
  case $mode in
  disk-create) kib=$((size / 1024 / 4)) ;;
  disk-finish) kib=$((size / 1024 - 32)) ;;
  disk-events) kib=1536 ;;
  esac
  echo "reference file $size bytes; limit $kib KiB"
  run_limited "$kib" full.h5 "${extra[@]}" 2>err.txt
  rc=$?
  echo "--- stderr of the run on a full disk (exit $rc):"; cat err.txt; echo "---"
  if [ "$rc" -ne 0 ] && [ "$rc" -lt 128 ]; then ok "non-zero exit ($rc), not a signal"; else fail "exit $rc: expected 1..127"; fi
  grep -q "full.h5" err.txt && ok "the message names the file" || fail "the message names the file"
  grep -qiE "File too large|No space left|disk (is )?full|out of space" err.txt && ok "the message names the cause" ||
    fail "the message names the cause"
  if [ "$mode" = disk-events ]; then
    # Each rank meets the full disk with its own staging file: the first to meet it says so and
    # ends the job (run.cpp abort_rows); another may say it too before the job ends.
    grep -q "event logs" err.txt && ok "the message says the event logs did not fit" || fail "the message says the event logs did not fit"
    [ "$(grep -c . err.txt)" -le 2 ] && ok "at most one message per rank" || fail "at most one message per rank"
  else
    [ "$(grep -c . err.txt)" -eq 1 ] && ok "one message, not one per rank" || fail "one message, not one per rank"
  fi
  # Issue 19: the message names the space the run needs and the space that is free.
  grep -qE "needs [0-9.]+ [kMGT]?B.* [0-9.]+ [kMGT]?B (are )?free" err.txt && ok "the message names the space needed and free" ||
    fail "the message names the space needed and free"
  if [ "$mode" = disk-create ]; then
    [ ! -e full.h5.tmp ] && ok "no half-created full.h5.tmp left" || fail "no half-created full.h5.tmp left"
  elif [ "$mode" = disk-events ]; then
    [ -e full.h5 ] && [ "$(h5attr full.h5 complete)" = 0 ] && ok "the file is there, complete = 0" ||
      fail "the file is there, complete = 0"
  else
    [ -e full.h5 ] && [ "$(h5attr full.h5 complete)" = 0 ] && ok "the file is there, complete = 0" ||
      fail "the file is there, complete = 0"
  fi
  # Space freed: --resume must finish the job and give the undisturbed run's rows.
  mpirun -q -n 2 "$bin" run "$scene" --out full.h5 --resume --quiet "${extra[@]}" 2>err2.txt
  rc=$?
  if [ "$rc" -eq 0 ] && [ "$(h5attr full.h5 complete)" = 1 ] &&
     /usr/bin/python3 "$cmp_h5" ref.h5 full.h5 --expect-complete >cmp.txt 2>&1; then
    ok "--resume after freeing space finishes the file, /inputs and /samples identical to the undisturbed run"
  else
    echo "--- resume: exit $rc"; cat err2.txt; head -5 cmp.txt 2>/dev/null
    fail "--resume after freeing space finishes the file identical to the undisturbed run"
  fi
  ;;
vanished)
  mkdir out
  start=$(date +%s.%N)
  # TRIBOMC_TEST_SLOW_RANK0 (src/ensemble/run.cpp test hook): rank 0's first sample sleeps 4 s,
  # so the run is still going when the folder goes, however fast the machine.
  TRIBOMC_TEST_SLOW_RANK0=4 mpirun -q -n 2 -x TRIBOMC_TEST_SLOW_RANK0 "$bin" run "$scene" --out out/v.h5 --quiet 2>err.txt &
  pid=$!
  # Remove the folder once the file exists and rows are being written: the run creates
  # out/v.h5.tmp and renames it to out/v.h5 before the first row (src/ensemble/result_file.cpp), so
  # out/v.h5 is the sign. Up to 60 s: the pre-flight comes first, and under AddressSanitizer on a
  # loaded machine it took more than the 10 s waited before.
  for _ in $(seq 1 1200); do [ -e out/v.h5 ] && break; sleep 0.05; done
  sleep 0.5
  rm -rf out
  gone=$(date +%s.%N)
  wait $pid
  rc=$?
  end=$(date +%s.%N)
  echo "--- stderr (exit $rc), folder removed $(awk "BEGIN{printf \"%.1f\", $gone - $start}") s after the start, run ended $(awk "BEGIN{printf \"%.1f\", $end - $gone}") s later:"
  cat err.txt; echo "---"
  if [ "$rc" -ne 0 ] && [ "$rc" -lt 128 ]; then ok "non-zero exit ($rc), not a signal"; else fail "exit $rc: expected 1..127"; fi
  grep -q "out/v.h5" err.txt && ok "the message names the file" || fail "the message names the file"
  grep -qiE "No such file|vanished|removed|does not exist|deleted" err.txt && ok "the message names the cause" ||
    fail "the message names the cause"
  [ "$(grep -c . err.txt)" -eq 1 ] && ok "one message, not one per rank" || fail "one message, not one per rank"
  # Noticed while the rows are computed (rank 0 compares the path's device and inode at progress
  # ticks), not only when the final phase fails to reopen the file ("post-pass: HDF5: opening file").
  grep -qiE "vanished|removed|renamed" err.txt && ! grep -q "post-pass" err.txt &&
    ok "noticed while the rows are computed, and said so" || fail "noticed while the rows are computed, and said so"
  [ ! -e out ] && ok "nothing re-created the folder" || fail "nothing re-created the folder"
  ;;
one-rank)
  # A failure only one rank meets (here: MPMD launch, that rank alone gets a bad --set) must still
  # be printed, once, by that rank, and end the job with the error's exit code (src/cli/cmd_run.cpp).
  for bad in 0 1; do
    if [ $bad = 0 ]; then
      mpirun -q -n 1 "$bin" run "$scene" --out one.h5 --quiet --set model.k=3 : -n 1 "$bin" run "$scene" --out one.h5 --quiet 2>err.txt
      rc=$?
      want="error: model.k = 3: out of range"
    else
      mpirun -q -n 1 "$bin" run "$scene" --out one.h5 --quiet : -n 1 "$bin" run "$scene" --out one.h5 --quiet --set model.k=3 2>err.txt
      rc=$?
      want="error (rank 1): model.k = 3: out of range"
    fi
    echo "--- only rank $bad fails (exit $rc):"; cat err.txt; echo "---"
    [ "$rc" -eq 2 ] && ok "rank $bad alone: exit 2" || fail "rank $bad alone: exit $rc, expected 2"
    [ "$(grep -c . err.txt)" -eq 1 ] && grep -qF "$want" err.txt && ok "rank $bad alone: one line '$want ...'" ||
      fail "rank $bad alone: one line '$want ...'"
    rm -rf one.h5 one.h5.*
  done
  # The same error on every rank: one line, no rank mark, exit 2.
  mpirun -q -n 2 "$bin" run "$scene" --out one.h5 --quiet --set model.k=3 2>err.txt
  rc=$?
  [ "$rc" -eq 2 ] && [ "$(grep -c . err.txt)" -eq 1 ] && grep -q "^error: model.k = 3" err.txt &&
    ok "every rank fails: one line, exit 2" || { cat err.txt; fail "every rank fails: one line, exit 2 (exit $rc)"; }
  ;;
*) echo "unknown mode $mode"; exit 2 ;;
esac
finish
