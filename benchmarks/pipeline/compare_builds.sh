#!/usr/bin/env bash
# Two builds of patchseg side by side on the same machine in one run:
#   compare_builds.sh BEFORE AFTER DATASET MESH MODEL WORKDIR [ROUNDS [TASKS]]
# Times `segment MESH` and `preprocess DATASET` (every mesh, m = 50) with
# BEFORE, then AFTER, ROUNDS times (default 3; bench_end_to_end.sh), so slow
# drifts of the machine fall on both alike. The segment rounds run first: a
# preprocess writes and deletes a cache of gigabytes, and its writeback slowed
# a segment run right after it by up to 20%. TASKS (default "segment
# preprocess") picks the tasks. Prints each measurement as a JSON line, then
# one line per task with the medians and AFTER / BEFORE (and the median seconds
# of each --timings stage, for the builds that have it).
set -euo pipefail
before="$1" after="$2" dataset="$3" mesh="$4" model="$5" work="$6" rounds="${7:-3}" tasks="${8:-segment preprocess}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mkdir -p "$work"
log="$work/compare_builds.jsonl"
: > "$log"
for task in $tasks; do
  for round in $(seq "$rounds"); do
    for build in before after; do
      bin="$before"
      [ "$build" = after ] && bin="$after"
      if [ "$task" = segment ]; then
        line="$("$here/bench_end_to_end.sh" "$bin" segment "$mesh" "$model" "$work/$build")"
      else
        line="$("$here/bench_end_to_end.sh" "$bin" preprocess "$dataset" "$work/$build" 50)"
      fi
      line="{\"build\": \"$build\", \"round\": $round, ${line#\{}"
      echo "$line" | tee -a "$log"
    done
  done
done
python3 - "$log" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
for task in sorted({r["bench"] for r in rows}, reverse=True):
    med = {b: statistics.median(r["wall_s"] for r in rows if r["bench"] == task and r["build"] == b)
           for b in ("before", "after")}
    rss = {b: statistics.median(r["peak_rss_mib"] for r in rows if r["bench"] == task and r["build"] == b)
           for b in ("before", "after")}
    print(json.dumps({"task": task, "rounds": sum(1 for r in rows if r["bench"] == task) // 2,
                      "median_wall_s_before": med["before"], "median_wall_s_after": med["after"],
                      "after_over_before": round(med["after"] / med["before"], 4),
                      "median_peak_rss_mib_before": rss["before"], "median_peak_rss_mib_after": rss["after"]}))
    for b in ("before", "after"):
        timed = [r["stages_s"] for r in rows if r["bench"] == task and r["build"] == b and r.get("stages_s")]
        if timed:
            stages = {s: statistics.median(t[s] for t in timed if s in t) for s in timed[0]}
            print(json.dumps({"task": task, "build": b, "median_stages_s": stages}))
PY
