#!/usr/bin/env bash
# Process test: `skein run` killed with SIGKILL in the middle of a lockstep flight (issue 15, no
# orphans). It can neither stop its children nor write anything, so every child must end by
# itself (PR_SET_PDEATHSIG: SIGTERM when the launcher dies): no process of the domain is left,
# the supervisor writes the run folder with what it logged, marked incomplete because it was
# stopped by SIGTERM, and the next run on the same domain flies the whole scenario (it hears no
# leftover swarm).
# Usage: launcher_killed.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"
pid=""
on_exit() { if [ -n "$pid" ] && kill -0 "$pid" 2> /dev/null; then kill -KILL "$pid"; fi; }

# Wait for the record to pass tick 300, then kill the launcher outright.
start_run_until_tick 300
children=$(pgrep -P "$pid" | tr '\n' ' ')
[ -n "$children" ] || fail "the launcher has no children"
kill -KILL "$pid"
wait "$pid" 2> /dev/null
pid=""
# Every child ends by itself: wait (bounded, 15 s) for the last one.
for _ in $(seq 1 150); do
  left=""
  for c in $children; do kill -0 "$c" 2> /dev/null && left="$left $c"; done
  [ -z "$left" ] && break
  sleep 0.1
done
[ -z "$left" ] || { ps -o pid,args -p ${left// /,}; fail "children outlived their SIGKILLed launcher:$left"; }
echo "ok   all $(echo $children | wc -w) children ended after the launcher's SIGKILL"
check_no_processes "$domain"
[ -f "$work/run/summary.json" ] || fail "the supervisor wrote no run folder"
grep -q '"complete": false' "$work/run/summary.json" || fail "the record is not marked incomplete"
grep -q 'stopped by SIGTERM' "$work/run/summary.json" || fail "summary.json does not say why it stopped"
echo "ok   the supervisor wrote an incomplete record that says it was stopped"
# The same domain at once: nobody left to hear.
"$skein" run "$scenario" --out "$work/again" --domain "$domain" --loopback --no-plots --quiet \
  --set time.duration_s=20 > "$work/again.log" 2>&1 || { show_log "$work/again.log" 20; fail "the next run on the domain failed"; }
grep -q '"complete": true' "$work/again/summary.json" || fail "the next run's record is not complete"
check_no_processes "$domain"
echo "launcher_killed: every child ended with its launcher, the domain is free again"
