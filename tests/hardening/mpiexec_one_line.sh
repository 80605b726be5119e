#!/bin/bash
# One line per error under mpiexec (issue 18 item 8): jobs/local.sh runs mpiexec with -q, so a bad
# scene gives tribomc's one line and exit 2, without Open MPI's "Primary job terminated normally"
# and "mpiexec detected that one or more processes exited" blocks; more ranks than slots (which
# -q would hide: exit 1 and no text) is one line and exit 2 too; a failure Open MPI reports without
# text gets a line saying how to see it.
#   usage: mpiexec_one_line.sh TRIBOMC SOURCE_DIR WORKDIR
set -uo pipefail
bin=$(readlink -f "$1") src=$(readlink -f "$2") dir=$3
mkdir -p "$dir" && cd "$dir" || exit 1
export TRIBOMC=$bin
fail() { echo "FAIL: $*"; exit 1; }
printf '[model]\nk = 2.5\n' > BAD.toml

one_line() {  # WHAT EXPECTED_RC OUTPUT RC
  local what=$1 want=$2 text=$3 rc=$4
  echo "$what (exit $rc):"
  echo "$text" | sed 's/^/  | /'
  [ "$rc" = "$want" ] || fail "$what: exit $rc, expected $want"
  [ "$(printf '%s\n' "$text" | wc -l)" = 1 ] || fail "$what: more than one line"
  case "$text" in *"Primary job"*|*"mpiexec detected"*|*"-----"*) fail "$what: Open MPI's banner" ;; esac
}

text=$(bash "$src/jobs/local.sh" BAD.toml OUT.h5 2>&1); rc=$?
one_line "bad scene" 2 "$text" "$rc"
case "$text" in "error: model.k = 2.5: "*"0 <= k <= 1"*) ;; *) fail "bad scene: not tribomc's message" ;; esac
[ ! -e OUT.h5 ] || fail "bad scene: OUT.h5 was created"

text=$(env -u OMPI_MCA_rmaps_base_oversubscribe RANKS=999 bash "$src/jobs/local.sh" BAD.toml OUT.h5 2>&1); rc=$?
one_line "more ranks than slots" 2 "$text" "$rc"
case "$text" in *"RANKS = 999"*slots*) ;; *) fail "more ranks than slots: the message does not name RANKS and the slots" ;; esac

# What -q hides gets named: an mpiexec option that makes mpiexec fail without a word.
text=$(env -u OMPI_MCA_rmaps_base_oversubscribe MPIEXEC_FLAGS="-n 999" bash "$src/jobs/local.sh" BAD.toml OUT.h5 2>&1); rc=$?
one_line "a silent mpiexec failure" 1 "$text" "$rc"
case "$text" in *"without a message"*"rerun without -q"*) ;; *) fail "silent failure: not explained" ;; esac
echo "one line per error under mpiexec: ok"
