#!/usr/bin/env bash
# Swarm scaling: runs the generated swarm scene (tools/swarm-scene.sh) with 5
# and with 50 vehicles for 10 s each and prints the wall times, the peak RSS
# and their ratio as one JSON line (issue: 50 vehicles in at most 10x the time
# of 5). Progress lines show while each runs on a terminal.
# Usage: tools/bench-swarm.sh [SMALL LARGE SECONDS]   (defaults 5 50 10)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
marssim="${MARSSIM:-$here/../build/app/marssim}"
small=${1:-5}; large=${2:-50}; seconds=${3:-10}
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
run() {  # N -> "wall_s max_rss_kb"
  "$here/swarm-scene.sh" "$1" "$seconds" > "$work/swarm_$1.yaml"
  /usr/bin/time -f "%e %M" -o "$work/time_$1" "$marssim" run "$work/swarm_$1.yaml" --out "$work/out_$1" >&2
  cat "$work/time_$1"
}
read -r ws rs < <(run "$small")
read -r wl rl < <(run "$large")
echo "{\"seconds\": $seconds, \"small\": {\"vehicles\": $small, \"wall_s\": $ws, \"max_rss_mb\": $((rs / 1024))}," \
     "\"large\": {\"vehicles\": $large, \"wall_s\": $wl, \"max_rss_mb\": $((rl / 1024))}," \
     "\"wall_ratio\": $(awk "BEGIN {printf \"%.2f\", $wl / $ws}")}"
