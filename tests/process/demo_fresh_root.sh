#!/usr/bin/env bash
# Process test: what the README's first command does, the way a newcomer does it. `./skein demo`
# (its own code path, with the test build's binary instead of a release build) into an output
# root that does not exist yet: exit 0, both paper scenarios flown as separate processes and
# identical to `skein sim`, the plots there, nothing left running, no shared-memory file left.
# Usage: demo_fresh_root.sh SKEIN REPO_ROOT DOMAIN
skein=$1 repo=$2 domain=$3
. "$(dirname "$0")/common.sh"

out="$work/not/yet/there"  # three levels that nothing has created
shm_before=$(ls /dev/shm 2> /dev/null | sort)
SKEIN_DEMO_DOMAIN=$domain bash "$repo/skein" demo --bin "$skein" --out "$out" > "$work/demo.log" 2>&1
rc=$?
show_log "$work/demo.log" 40
[ $rc -eq 0 ] || fail "./skein demo exited $rc"
for name in paper_preserved paper_split; do
  d="$out/$name"
  [ -f "$d/summary.json" ] || fail "$d/summary.json missing"
  grep -q '"producer": "supervisor"' "$d/summary.json" || fail "$name was not flown by the distributed swarm"
  grep -q '"complete": true' "$d/summary.json" || fail "$name: the record is not complete"
  for p in supervisor radar "agent 1" "agent 5"; do
    grep -q "\"name\": \"$p\"" "$d/processes.json" || fail "$name: no process '$p' in processes.json"
  done
  for png in trajectory.png distance.png; do
    [ -s "$d/$png" ] || fail "$name: plot $png missing"
  done
  "$skein" compare "$d-sim" "$d" > /dev/null || fail "$name differs from skein sim"
  grep -q "^  $name: $d/" "$work/demo.log" || fail "the results list does not name $d/"
done
ls "$out" | grep -q -e partial -e journal && fail "a partial folder or a journal was left in $out"
check_no_processes "$domain"
left=$(shm_left "$shm_before")
[ -z "$left" ] || fail "shared-memory files left: $(echo "$left" | tr '\n' ' ')"
echo "demo_fresh_root: the demo flew into a new output root, both paper scenarios equal skein sim"
