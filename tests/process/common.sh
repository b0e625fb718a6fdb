# Shared by the process tests (sourced): `fail`, a `skein run` with one retry of a stalled start,
# and the check that no process of the test's domain is left.
#
# Known problem (open): about one start in a few dozen stalls (one agent's samples never reach
# a reader, the run ends on its stall timeout). That attempt is shown in full and retried once,
# so the log keeps every occurrence; a second failure fails the test.

fail() { echo "FAIL: $*"; exit 1; }

# run_skein_with_retry LOG ARGS...: `$skein run ARGS... > LOG 2>&1`, once more if it failed with
# anything but 0 or 3 (a violation is a verdict, not a stall). Leaves the exit code in $rc.
run_skein_with_retry() {
  local log=$1
  shift
  local attempt
  for attempt in 1 2; do
    "$skein" run "$@" > "$log" 2>&1
    rc=$?
    if [ $rc -eq 0 ] || [ $rc -eq 3 ] || [ $attempt -eq 2 ]; then break; fi
    echo "RETRY: attempt $attempt of skein run exited $rc (stalled start); its log:"
    grep -v "supervisor: tick" "$log" | tail -n 25
  done
  grep -v "supervisor: tick" "$log" | tail -n 22
}

# No skein role process of this domain is left (the launcher reaps its children).
check_no_processes() {
  if pgrep -f -- "--domain $1( |$)" > /dev/null; then
    pgrep -af -- "--domain $1( |$)"
    fail "processes of domain $1 are still running"
  fi
}
