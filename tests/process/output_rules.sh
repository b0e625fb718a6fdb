#!/usr/bin/env bash
# Process test: `skein run` checks its output before it starts a process, and --force never
# destroys what Skein did not write.
#   * a folder with someone's file in it, with --force: refused (exit 2), the file kept;
#   * an output folder that holds the input scenario: refused;
#   * an output under a file, or on a read-only mount: refused, the path named;
#   * --stall-timeout 0 and --startup-timeout -1: refused;
#   * each refusal comes before any process starts (no "skein run:" banner, no role process);
#   * a run folder Skein wrote is replaced by --force.
# Usage: output_rules.sh SKEIN SCENARIO DOMAIN
skein=$1 scenario=$2 domain=$3
. "$(dirname "$0")/common.sh"
on_exit() { if [ -n "${ro:-}" ] && mountpoint -q "$ro"; then umount "$ro"; fi; }

# refused NAME PATTERN ARGS...: skein run ARGS exits 2, says PATTERN, starts nothing.
refused() {
  local name=$1 pattern=$2
  shift 2
  "$skein" run "$@" --domain "$domain" --loopback --no-plots > "$work/out.txt" 2>&1
  local code=$?
  [ $code -eq 2 ] || { cat "$work/out.txt"; fail "$name: exit $code, expected 2"; }
  grep -q -- "$pattern" "$work/out.txt" || { cat "$work/out.txt"; fail "$name: no '$pattern' in the message"; }
  grep -q "^skein run:" "$work/out.txt" && fail "$name: processes were started before the refusal"
  check_no_processes "$domain"
  echo "ok   $name: $(head -n 1 "$work/out.txt")"
}

mkdir -p "$work/mine/sub"
echo "my notes" > "$work/mine/notes.txt"
refused "force on a folder Skein did not write" "which Skein did not write" "$scenario" --out "$work/mine" --force
[ "$(cat "$work/mine/notes.txt")" = "my notes" ] && [ -d "$work/mine/sub" ] || fail "--force destroyed a folder Skein did not write"

mkdir -p "$work/proj/scenarios"
cp "$scenario" "$work/proj/scenarios/s.yaml"
refused "output contains the input" "contains the input" "$work/proj/scenarios/s.yaml" --out "$work/proj" --force
[ -f "$work/proj/scenarios/s.yaml" ] || fail "the input scenario was removed"

echo x > "$work/file"
refused "output under a file" "$work/file" "$scenario" --out "$work/file/run"
ro="$work/ro"
mkdir -p "$ro"
if mount -t tmpfs -o ro,size=64k tmpfs "$ro" 2> /dev/null; then
  refused "read-only output" "Read-only file system" "$scenario" --out "$ro/run"
  umount "$ro"
else
  echo "skip read-only output: cannot mount a tmpfs here"
fi
refused "stall timeout 0" "stall-timeout 0" "$scenario" --out "$work/a" --stall-timeout 0
refused "negative startup timeout" "startup-timeout -1" "$scenario" --out "$work/a" --startup-timeout -1

# A run folder Skein wrote: --force replaces it (a short flight, twice).
run_skein_with_retry "$work/run1.log" "$scenario" --out "$work/new/deep/run" --domain "$domain" \
  --loopback --no-plots --set time.duration_s=3
[ $rc -eq 0 ] || fail "a short run into a new folder exited $rc"
run_skein_with_retry "$work/run2.log" "$scenario" --out "$work/new/deep/run" --force \
  --domain "$domain" --loopback --no-plots --set time.duration_s=3
[ $rc -eq 0 ] || fail "--force on a run folder Skein wrote exited $rc"
grep -q '"complete": true' "$work/new/deep/run/summary.json" || fail "the replaced folder is not complete"
check_no_processes "$domain"
echo "output_rules: every refusal came before any process started; Skein's own folder was replaced"
