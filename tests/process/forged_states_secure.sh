#!/usr/bin/env bash
# Process test: the forgeries of forged_states.sh against a swarm with DDS Security
# (skein run --secure DIR, a PKI from skein pki init), in lockstep.
#   1. A forger with agent 2's certificate (skein inject --forge 3 --secure DIR --identity agent-2)
#      hears agent 3 (agent 2 may read every state) and publishes agent 3's states as its own:
#      the gates reject them as foreign_writer (its participant is authenticated as agent-2, not
#      agent-3), nobody asks to rejoin, the record is complete, the flight is skein sim's. A
#      process that took a forgery would fly (or record) another flight, so the comparison with
#      skein sim covers every process; the rejects show the forgeries were delivered. Not every
#      process need count them: a process that has not matched the forger yet when it stops
#      forging hears none (docs/known-problems.md#secure-discovery-stalls).
#   2. A forger without a certificate (skein inject --forge 3, no --secure) hears nothing and
#      reaches nobody: no sample of agent 3 seen, not one reject anywhere, the flight again.
# Usage: forged_states_secure.sh SKEIN SCENARIO DOMAIN [--set k=v ...]
skein=$1 scenario=$2 domain=$3
shift 3
. "$(dirname "$0")/common.sh"
run_pid=""
on_exit() { [ -n "$run_pid" ] && kill "$run_pid" 2> /dev/null; wait 2> /dev/null; }

"$skein" pki init "$work/pki" --agents 5 > /dev/null || fail "skein pki init failed"
"$skein" sim "$scenario" --out "$work/sim" --no-plots --quiet "$@" || fail "skein sim failed"

# A stalled start is shown and retried, up to 3 attempts.
beside_attempts=3

# 1. agent 2's certificate, agent 3's states. The forger starts once every agent's discovery is
# complete, so that it does not join during the swarm's own handshakes.
beside_inject_after=5
run_beside_injector "--forge 3 --identity agent-2" --secure "$work/pki" "$@"
unset beside_inject_after
[ $inject_rc -eq 0 ] || fail "skein inject --forge with agent 2's certificate failed"
[ $rc -eq 0 ] || { show_log "$work/run.log" 40; fail "skein run --secure exited $rc"; }
grep -q "DDS Security" "$work/run.log" || fail "the run did not say it was secure"
grep -qE "forged agent 3: [1-9][0-9]* samples one tick on" "$work/inject.log" ||
  fail "the forger with a certificate sent nothing"
forger_ran_to_the_end "$work/inject.log" "$work/run/states.csv" 3
grep -q "rejected agent_state (foreign_writer.*is not authenticated as agent 3" "$work/run.log" ||
  fail "no foreign_writer rejection naming the authenticated identity"
! grep -q "asking to rejoin" "$work/run.log" || fail "an agent was made to believe it was dropped"
grep -q '"complete": true' "$work/run/summary.json" || fail "the supervisor's record is not complete"
# Which processes counted the forgeries (summary.json): at least one must have.
counted=$(every_process_counted foreign_writer "$work/run/summary.json" 2>&1)
missing=$(printf '%s\n' "$counted" | grep -c "^no foreign_writer rejects of")
[ "$missing" -lt 7 ] || fail "summary.json: no process counted a forgery"
echo "ok   $((7 - missing)) of 7 processes counted the forgeries as foreign_writer${counted:+ (}$(printf '%s' "$counted" | tr '\n' ';')${counted:+)}"
"$skein" compare "$work/sim" "$work/run" > "$work/cmp.txt" ||
  { cat "$work/cmp.txt"; fail "the flight changed (forger with agent 2's certificate)"; }
echo "ok   agent 2's certificate cannot speak for agent 3"
check_no_processes "$domain"

# 2. No certificate at all (a stalled start retried, as above): only the run has --secure.
beside_run_args=(--secure "$work/pki")
beside_inject_may_fail=1
run_beside_injector "--forge 3 --startup-timeout 15" "$@"
[ $rc -eq 0 ] || { show_log "$work/run.log" 40; fail "skein run --secure exited $rc"; }
[ $inject_rc -ne 0 ] || fail "the forger without a certificate said it forged"
grep -q "no sample of agent 3 seen" "$work/inject.log" || fail "the forger without a certificate heard agent 3"
! grep -q "foreign_writer" "$work/run.log" "$work/run/summary.json" ||
  { grep "foreign_writer" "$work/run.log" | head; fail "a sample of the forger reached a gate"; }
"$skein" compare "$work/sim" "$work/run" > "$work/cmp2.txt" ||
  { cat "$work/cmp2.txt"; fail "the flight changed (forger without a certificate)"; }
echo "ok   a participant without a certificate sees nothing and injects nothing"
check_no_processes "$domain"
echo "forged_states_secure: every forgery failed, the flight is skein sim's"
