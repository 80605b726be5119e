#!/bin/sh
# CTest driver for `tribomc check` (tests/io/CMakeLists.txt): runs the real binary and asserts the
# exit code, that a bad scene gives exactly one line on stderr, and that --json is one valid
# JSON object. Usage: check_cli.sh MODE TRIBOMC SCENE
set -u
mode=$1 bin=$2 scene=$3
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
fail() { echo "FAIL: $*"; echo "--- stdout"; cat "$out"; echo "--- stderr"; cat "$err"; exit 1; }
case $mode in
  good)
    "$bin" check "$scene" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc, expected 0"
    [ -s "$err" ] && fail "stderr not empty"
    grep -q '^k = 0.987$' "$out" || fail "effective k not printed" ;;
  bad)
    "$bin" check "$scene" >"$out" 2>"$err"; rc=$?
    [ $rc -eq 2 ] || fail "exit $rc, expected 2"
    [ "$(wc -l <"$err")" -eq 1 ] || fail "expected exactly one line on stderr"
    grep -q 'model.kk = 0.95: unknown key (did you mean model.k?)' "$err" || fail "message" ;;
  badset)
    "$bin" check "$scene" --set model.k=1.5 >"$out" 2>"$err"; rc=$?
    [ $rc -eq 2 ] || fail "exit $rc, expected 2"
    [ "$(wc -l <"$err")" -eq 1 ] || fail "expected exactly one line on stderr"
    grep -q 'model.k = 1.5: out of range (allowed: 0 <= k <= 1)' "$err" || fail "message" ;;
  json)
    "$bin" check --set model.k=0.95 "$scene" --set design.samples=4096 --json >"$out" 2>"$err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc, expected 0"
    /usr/bin/python3 - "$out" <<'PY' || fail "JSON"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["params"]["k"] == 0.95 and d["params"]["omega1"] == 2.5, d["params"]
assert d["effects"] == {"impacts": True, "stick": True, "heat": False, "wear": False}, d["effects"]
assert d["solver"]["horizon"] == 100 and d["design"]["samples"] == 4096 and d["uncertain"] == []
PY
    ;;
  *) echo "unknown mode $mode"; exit 1 ;;
esac
exit 0
