#!/usr/bin/env bash
# Process test: `skein run` onto a full disk (a 1 MiB tmpfs, mounted in a private mount namespace
# so that nothing outlives the test). The supervisor's journal cannot be written: said once, with
# the path; the run stops with a non-zero exit; no journal, partial folder or run folder is left.
# Usage: full_disk.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"

command -v unshare > /dev/null || fail "unshare (util-linux) not found"
mkdir -p "$work/disk"
unshare --mount --propagation private bash -c '
  mount -t tmpfs -o size=1m tmpfs "$1" || exit 99
  "$2" run "$3" --out "$1/run" --domain "$4" --loopback --no-plots --set time.duration_s=60
  code=$?
  ls -A "$1" > "$1/../left.txt"
  exit $code' _ "$work/disk" "$skein" "$scenario" "$domain" > "$work/run.log" 2>&1
code=$?
show_log "$work/run.log" 15
[ $code -ne 99 ] || fail "cannot mount a tmpfs here"
[ $code -ne 0 ] || fail "skein run exited 0 on a full disk"
n=$(grep -c "No space left on device" "$work/run.log")
[ "$n" -ge 1 ] || fail "the full disk was not named"
[ "$(grep -c "cannot write journal" "$work/run.log")" -eq 1 ] || fail "the journal failure was not said exactly once"
grep -q "cannot write journal $work/disk/run.journal" "$work/run.log" || fail "the message does not name the journal's path"
left=$(cat "$work/left.txt")
[ -z "$left" ] || fail "left on the full disk: $left"
check_no_processes "$domain"
echo "full_disk: exit $code, said once with the path, nothing partial left"
