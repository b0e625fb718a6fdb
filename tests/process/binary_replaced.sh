#!/usr/bin/env bash
# Process test: the skein binary is removed while a run goes on (as a rebuild replaces it), and
# the run's later start of a process — agent AGENT restarted by FAULTS — still works, from the
# launcher's own image: the agent rejoins and the run ends with exit code 0.
# Usage: binary_replaced.sh SKEIN SCENARIO DOMAIN AGENT FAULTS [--set k=v ...]
skein=$1 scenario=$2 domain=$3 agent=$4 faults=$5
shift 5
. "$(dirname "$0")/common.sh"
pid=""
on_exit() { if [ -n "$pid" ] && kill -0 "$pid" 2> /dev/null; then kill -TERM "$pid"; wait "$pid"; fi; }

cp "$skein" "$work/skein"
"$work/skein" run "$scenario" --out "$work/run" --force --no-plots --domain "$domain" --loopback \
  --stall-timeout 20 --faults "$faults" "$@" > "$work/run.log" 2>&1 &
pid=$!
# Once the swarm flies (the supervisor's first status line), the file goes away.
for _ in $(seq 1 600); do
  grep -q "^supervisor: tick" "$work/run.log" && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.05
done
grep -q "^supervisor: tick" "$work/run.log" || { cat "$work/run.log"; fail "the swarm never flew"; }
grep -q "^FAULT restart:$agent" "$work/run.log" && fail "the restart came before the binary was removed: move it later"
rm "$work/skein"
wait "$pid"
rc=$?
pid=""
show_log "$work/run.log" 22
[ $rc -eq 0 ] || fail "skein run exited $rc after its binary was removed"
grep -q "^FAULT restart:$agent@.*started again" "$work/run.log" || fail "agent $agent was not started again"
grep -q "agent $agent: rejoining at tick" "$work/run.log" || fail "agent $agent did not rejoin"
grep -Eq "^agent $agent \(restarted\) +0 " "$work/run.log" ||
  fail "the restarted agent $agent did not end its run with exit code 0"
check_no_processes "$domain"
echo "binary_replaced: agent $agent started again from the launcher's image after the file was removed"
