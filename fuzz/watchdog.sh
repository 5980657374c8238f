#!/bin/bash
# Usage: fuzz/watchdog.sh [LOG] & (beside a `cargo fuzz run ... -fork=N` run of
# run_program; it ends when the run does). Kills are noted in LOG
# (default /tmp/fuzz-watchdog.log).
LOG=${1:-/tmp/fuzz-watchdog.log}
# Kill a libFuzzer process that has deadlocked: libFuzzer's timeout handler
# can fire inside malloc and then wait forever on malloc's lock. Two rules:
# a fork job running for over three times its own -max_total_time (time
# counted in 30 s samples in which it was not stopped, so SIGSTOP pauses for
# timing runs do not count), and a fork job or merge process (never the
# fork-mode parent, which only waits) whose CPU time has not moved in six
# samples (180 s) while not stopped.
declare -A seen cpu idle
while pgrep -f "cargo-fuzz fuzz run" >/dev/null; do
  for pid in $(pgrep -f "release/run_program "); do
    args=$(tr '\0' ' ' < /proc/$pid/cmdline 2>/dev/null)
    case "$args" in sh*) continue;; esac
    st=$(awk '{print $3}' /proc/$pid/stat 2>/dev/null)
    [ -z "$st" ] && continue
    [ "$st" = "T" ] && continue
    t=$(awk '{print $14 + $15}' /proc/$pid/stat 2>/dev/null)
    if [ "${cpu[$pid]:-x}" = "$t" ]; then idle[$pid]=$(( ${idle[$pid]:-0} + 1 )); else idle[$pid]=0; fi
    cpu[$pid]=$t
    case "$args" in *-stop_file=*|*-merge_inner=1*) ;; *) continue;; esac
    if [ "${idle[$pid]}" -ge 6 ]; then
      echo "$(date +%T) killed $pid: no CPU time for 180 s (deadlocked)" >> "$LOG"
      kill -9 $pid; continue
    fi
    case "$args" in *-stop_file=*) ;; *) continue;; esac
    seen[$pid]=$(( ${seen[$pid]:-0} + 30 ))
    mt=$(echo "$args" | grep -o -- "-max_total_time=[0-9]*" | tail -1 | cut -d= -f2)
    if [ -n "$mt" ] && [ "${seen[$pid]}" -gt $((3 * mt + 90)) ]; then
      echo "$(date +%T) killed $pid after ${seen[$pid]}s running (job limit ${mt}s)" >> "$LOG"
      kill -9 $pid
    fi
  done
  sleep 30
done
