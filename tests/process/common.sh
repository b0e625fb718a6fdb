# Shared by the process tests (sourced right after a script has read its arguments): the
# preamble (`set -u`, a work folder $work removed on exit), `fail`, a `skein run` with one retry of
# a stalled start, CSV columns read by their header name, and the check that no process of the
# test's domain is left.
#
# docs/known-problems.md: a start used to stall about once in a few dozen (the supervisor's
# reader matched an agent's writer after tick 0 had left its history; fixed, and tested by
# startup_unacknowledged.sh). A failed attempt is still shown in full and retried once, so the log
# keeps every occurrence; a second failure fails the test.
set -u
work=$(mktemp -d)
# A script with more to undo (children, mounts) defines on_exit; it runs before $work goes.
cleanup() {
  if declare -F on_exit > /dev/null; then on_exit; fi
  rm -rf "$work"
}
trap cleanup EXIT
# A column missing from a CSV (read in a subshell) ends the whole test through this signal.
trap 'exit 1' USR1

# fail MESSAGE: the test fails; with $fail_log set, the end of that log is shown too.
fail() {
  echo "FAIL: $*"
  if [ -n "${fail_log:-}" ]; then tail -n 20 "$fail_log" 2> /dev/null; fi
  exit 1
}

# show_log LOG LINES: the last LINES lines of a run's log, without the supervisor's status lines.
show_log() { grep -v "supervisor: tick" "$1" | tail -n "$2"; }

# show_logs FILE...: the last 3 lines of each log (show_log), each line prefixed by its file name.
show_logs() {
  local f
  for f in "$@"; do
    show_log "$f" 3 | sed "s|^|$(basename "$f"): |"
  done
}

# reap_roles: waits for every PID in the array pids (roles the test started itself), leaves their
# exit codes in the array codes, in the same order, empties pids, and shows the end of every
# $work/*.log.
reap_roles() {
  local p
  codes=()
  for p in "${pids[@]}"; do
    wait "$p"
    codes+=($?)
  done
  pids=()
  show_logs "$work"/*.log
}

# run_skein_with_retry LOG ARGS...: `$skein run ARGS... > LOG 2>&1`, once more if it failed with
# anything but 0 or 3 (a violation is a verdict, not a stall), unless NO_RETRY=1 (a test of the
# start itself, where a stall is what it looks for). Leaves the exit code in $rc.
run_skein_with_retry() {
  local log=$1
  shift
  local attempt last=2
  [ "${NO_RETRY:-0}" = 1 ] && last=1
  for attempt in $(seq $last); do
    "$skein" run "$@" > "$log" 2>&1
    rc=$?
    if [ $rc -eq 0 ] || [ $rc -eq 3 ] || [ $attempt -eq $last ]; then break; fi
    echo "RETRY: attempt $attempt of skein run exited $rc (stalled start); its log:"
    show_log "$log" 25
  done
  show_log "$log" 22
}

# start_run_until_tick TICK ARGS...: `$skein run $scenario --out $work/run ARGS...` (domain
# $domain, loopback, 60 s of flight; log $work/run.log) in the background, its PID in $pid, and
# waits (bounded, 120 s) until the supervisor's record passes TICK; the test fails if it never
# does.
start_run_until_tick() {
  local tick=$1
  shift
  "$skein" run "$scenario" --out "$work/run" --domain "$domain" --loopback --no-plots \
    --set time.duration_s=60 "$@" > "$work/run.log" 2>&1 &
  pid=$!
  local k=""
  for _ in $(seq 1 1200); do
    k=$(sed -n 's/^supervisor: tick \([0-9]*\) .*/\1/p' "$work/run.log" | tail -n 1)
    [ -n "$k" ] && [ "$k" -ge "$tick" ] && break
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  [ -n "$k" ] && [ "$k" -ge "$tick" ] || { tail -n 20 "$work/run.log"; fail "the flight never reached tick $tick"; }
}

# run_beside_injector INJECT_OPTIONS ARGS...: `$skein run $scenario ARGS...` (loopback, domain
# $domain, into $work/run, log $work/run.log) in the background while `skein inject
# INJECT_OPTIONS --scenario $scenario --domain $domain --loopback ARGS...` publishes on the same
# domain (log $work/inject.log, printed); INJECT_OPTIONS is one word list ("" for none). A failed
# attempt (either exits non-zero) is shown and retried once. Leaves the exit codes in $rc and
# $inject_rc; the caller's on_exit kills $run_pid if the test ends early. Set before the call
# (and unset after) to change that:
#   beside_attempts=N         N attempts instead of 2
#   beside_run_args=(...)     more arguments for skein run only
#   beside_inject_after=N     start skein inject once N processes logged "discovery complete"
#   beside_inject_may_fail=1  an attempt succeeds when skein run exits 0, whatever inject did
run_beside_injector() {
  local inject_options=$1
  shift
  local attempt attempts=${beside_attempts:-2}
  local -a run_args=()
  [ -n "${beside_run_args+x}" ] && run_args=("${beside_run_args[@]}")
  for ((attempt = 1; attempt <= attempts; attempt++)); do
    "$skein" run "$scenario" --out "$work/run" --force --no-plots --domain "$domain" --loopback \
      --stall-timeout 10 "${run_args[@]}" "$@" > "$work/run.log" 2>&1 &
    run_pid=$!
    if [ "${beside_inject_after:-0}" -gt 0 ]; then
      for _ in $(seq 1 600); do
        [ "$(grep -c ": discovery complete" "$work/run.log")" -ge "$beside_inject_after" ] && break
        kill -0 "$run_pid" 2> /dev/null || break
        sleep 0.1
      done
    fi
    # shellcheck disable=SC2086  # the options are words
    "$skein" inject $inject_options --scenario "$scenario" --domain "$domain" --loopback "$@" \
      > "$work/inject.log" 2>&1
    inject_rc=$?
    cat "$work/inject.log"
    wait "$run_pid"
    rc=$?
    run_pid=""
    if { [ $rc -eq 0 ] && { [ $inject_rc -eq 0 ] || [ "${beside_inject_may_fail:-0}" = 1 ]; }; } ||
      [ $attempt -eq "$attempts" ]; then break; fi
    echo "RETRY: attempt $attempt: skein run exited $rc, skein inject $inject_rc; the run's log:"
    show_log "$work/run.log" 25
  done
}

# fly_with_faults STALL_TIMEOUT FAULTS [ARGS...]: `skein run $scenario` in lockstep over loopback
# into $work/run (log $work/run.log), retried as above, with the fault plan FAULTS; the test fails
# unless it exits 0.
fly_with_faults() {
  local stall=$1 faults=$2
  shift 2
  run_skein_with_retry "$work/run.log" "$scenario" --out "$work/run" --force --no-plots \
    --domain "$domain" --loopback --stall-timeout "$stall" --faults "$faults" "$@"
  [ $rc -eq 0 ] || fail "skein run exited $rc (3: a violation)"
}

# csv_awk [AWK OPTIONS...] PROGRAM FILE: awk over a CSV file of a run folder, its columns named by
# the header: col("tick") is the field of column tick on the current row. The header row is not
# given to PROGRAM. A quoted field may hold commas; col() gives it unquoted. A name the header
# does not have fails the whole test (even from a subshell), so that a renamed column cannot pass
# silently.
_csv_prelude='
function col(name) {
  if (!(name in _idx)) {
    printf "FAIL: %s has no column \"%s\" (header: %s)\n", FILENAME, name, _header > "/dev/stderr"
    system("kill -USR1 " _test_pid)
    exit 3
  }
  return _f[_idx[name]]
}
function _split_row(   line, parts, n, i) {
  line = $0
  if (index(line, "\"")) {  # the commas inside quotes hidden, the quotes dropped ("" is one)
    n = split(line, parts, "\"")
    line = parts[1]
    for (i = 2; i <= n; ++i) {
      if (i % 2 == 0) gsub(",", "\034", parts[i])
      else if (parts[i] == "" && i < n) line = line "\""
      line = line parts[i]
    }
  }
  n = split(line, _f, ",")
  for (i = 1; i <= n; ++i) if (index(_f[i], "\034")) gsub("\034", ",", _f[i])
}
NR == 1 { _header = $0; for (i = split($0, _h, ","); i > 0; --i) _idx[_h[i]] = i; next }
{ _split_row() }
'
csv_awk() {
  local args=()
  while [ $# -gt 2 ]; do
    args+=("$1")
    shift
  done
  awk -v _test_pid=$$ "${args[@]}" "$_csv_prelude$1" "$2"
}

# agent_ids STATES_CSV: the agent ids of a run, one a line, in numeric order.
agent_ids() { csv_awk '{ print col("id") }' "$1" | sort -un; }

# last_of STATES_CSV AGENT COLUMN: that agent's value of COLUMN on its last row.
last_of() { csv_awk -v a="$2" -v c="$3" 'col("id") == a { x = col(c) } END { print x }' "$1"; }

# forger_ran_to_the_end INJECT_LOG STATES_CSV AGENT: the forger of `skein inject --forge AGENT`
# stopped at that agent's own last sample (it comes after the record's last tick), not before: a
# forger that took its own forged last sample for the agent's stopped early (fixed 2026-12-24), and
# a process that had not yet matched it heard no forgery at all.
forger_ran_to_the_end() {
  local stopped last
  stopped=$(sed -n "s/^inject: stopped at agent $3's last sample, tick \([0-9]*\)$/\1/p" "$1")
  last=$(last_of "$2" "$3" tick)
  [ -n "$stopped" ] && [ -n "$last" ] && [ "$stopped" -ge "$last" ] ||
    fail "the forger stopped at tick ${stopped:-?} ($(grep "^inject: stopped" "$1")), agent $3's last is ${last:-?}"
  echo "ok   the forger forged until agent $3's last sample (tick $stopped; the record ends at $last)"
}

# has_event EVENTS_CSV EVENT AGENT DETAIL_END: some EVENT row names AGENT (column agent; "" for
# any) and its detail ends with DETAIL_END ("" for any).
has_event() {
  csv_awk -v e="$2" -v a="$3" -v d="$4" '
    col("event") == e && (a == "" || col("agent") == a) &&
    (d == "" || substr(col("detail"), length(col("detail")) - length(d) + 1) == d) { found = 1 }
    END { exit !found }' "$1"
}

# No skein role process of this domain is left (the launcher reaps its children).
check_no_processes() {
  if pgrep -f -- "--domain $1( |$)" > /dev/null; then
    pgrep -af -- "--domain $1( |$)"
    fail "processes of domain $1 are still running"
  fi
}

# shm_left BEFORE: the /dev/shm files that are not in the list BEFORE (from `ls /dev/shm | sort`)
# and that no live process holds open or mapped, one per line: what this test's processes left,
# once check_no_processes has passed. A file another run beside the test has in use is not
# counted (the launcher's remove_stale_shm uses the same rule).
shm_left() {
  local before=$1 held
  # Every /dev/shm path some process has open or mapped, read once.
  held=$( (ls -l /proc/[0-9]*/fd 2> /dev/null; cat /proc/[0-9]*/maps 2> /dev/null) |
    grep -o '/dev/shm/[^ ]*' | sed 's|^/dev/shm/||' | sort -u)
  comm -13 <(echo "$before") <(ls /dev/shm 2> /dev/null | sort) | comm -23 - <(echo "$held") |
    grep -v '^$'
}

# check_kill_outcome RUN VICTIM: the expected outcome of killing agent VICTIM mid-flight (the fault
# matrix's kill, fault_kill.sh, and a container killed by podman, containers.sh), read from the
# run folder RUN: every survivor reported the victim lost, the victim's rows end before the run's,
# and every survivor reached the goal.
check_kill_outcome() {
  local run=$1 victim=$2 states agents a last_all last_victim arrived
  states="$run/states.csv"
  agents=$(agent_ids "$states")
  for a in $agents; do
    [ "$a" = "$victim" ] && continue
    has_event "$run/events.csv" agent_lost "$victim" "by agent $a" ||
      fail "agent $a did not report agent $victim lost (events.csv)"
  done
  echo "ok   every survivor reported agent $victim lost"
  last_all=$(csv_awk '{ if (col("tick") > m) m = col("tick") } END { print m + 0 }' "$states")
  last_victim=$(csv_awk -v v="$victim" 'col("id") == v { if (col("tick") > m) m = col("tick") } END { print m + 0 }' \
    "$states")
  [ "$last_victim" -lt "$last_all" ] || fail "agent $victim's rows do not end (last $last_victim of $last_all)"
  echo "ok   agent $victim's rows end at tick $last_victim (the run at $last_all)"
  # Survivors at the goal: their last row says arrived.
  for a in $agents; do
    [ "$a" = "$victim" ] && continue
    arrived=$(last_of "$states" "$a" arrived)
    [ "$arrived" = "1" ] || fail "agent $a did not reach the goal (arrived=$arrived)"
  done
  echo "ok   every survivor reached the goal"
}

# hosts_left DOMAIN: what of `skein run --hosts` on DOMAIN is there, one name a line (its
# namespaces skein-dD-*, its bridge and veths skdD*); nothing when none is.
hosts_left() {
  { ip netns list 2> /dev/null | awk '{ print $1 }' | grep -E "^skein-d$1-"
    ls /sys/class/net | grep -E "^skd$1(br|h[0-9]+)$"; } || true
}
# check_no_hosts_left DOMAIN WHEN: the test fails, saying when, unless hosts_left is empty.
check_no_hosts_left() {
  local left
  left=$(hosts_left "$1")
  [ -z "$left" ] || fail "$2: left behind: $(echo $left)"
}

# every_process_counted REASON SUMMARY_JSON: true when every process of a 5-agent swarm (agents
# 1..5, the radar, the supervisor) counted at least one reject of REASON in summary.json;
# otherwise prints which did not.
every_process_counted() {
  awk -v reason="$1" '
    /"rejects": \{/ { in_rejects = 1 }
    in_rejects && match($0, /"(agent [0-9]+|radar|supervisor)": \{/) { proc = substr($0, RSTART + 1, RLENGTH - 5) }
    in_rejects && proc != "" && $0 ~ "\"" reason "\": [0-9]+" { match($0, /: [0-9]+/); n[proc] = substr($0, RSTART + 2, RLENGTH - 2) + 0 }
    END {
      for (i = 1; i <= 5; i++) procs[i] = "agent " i
      procs[6] = "radar"; procs[7] = "supervisor"
      for (p = 1; p <= 7; p++) if (n[procs[p]] <= 0) { print "no " reason " rejects of " procs[p]; bad = 1 }
      exit bad
    }' "$2"
}
