#!/usr/bin/env bash
# End-to-end speed of the command line, one JSON line per measurement:
#   bench_end_to_end.sh PATCHSEG segment MESH MODEL WORKDIR
#     {"bench": "segment", "mesh": ..., "vertices": N, "wall_s": ..., "peak_rss_mib": ..., "stages_s": {...}}
#   bench_end_to_end.sh PATCHSEG preprocess DATASET WORKDIR [M]
#     {"bench": "preprocess", "dataset": ..., "meshes": N, "wall_s": ..., "peak_rss_mib": ..., "cache_bytes": ...,
#      "stages_s": {...}}
# Wall time and peak resident memory come from GNU time (/usr/bin/time -v);
# stages_s is the command's --timings table (seconds per stage, "other" and
# "total"; preprocess sums each stage over the meshes and its threads), empty
# with a build older than --timings.
set -euo pipefail
patchseg="$1"
what="$2"
shift 2
timings=()
help="$("$patchseg" "$what" --help 2> /dev/null || true)"
[[ "$help" == *--timings* ]] && timings=(--timings)

# measure LOG CMD...: runs CMD under /usr/bin/time -v, stdout to LOG.out; sets wall and rss.
measure() {
  local log="$1"
  shift
  /usr/bin/time -v "$@" > "$log.out" 2> "$log.time"
  wall="$(awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + t[i]; print s }' "$log.time")"
  rss="$(awk -F': ' '/Maximum resident set size/ { printf "%.1f", $2 / 1024 }' "$log.time")"
  # The --timings table ("  stage name   1.234 s  5.6%") as a JSON object.
  stages="$(awk '/^  [a-zA-Z].* [0-9.]+ s/ { seconds = $0; sub(/ s( .*)?$/, "", seconds); sub(/.* /, "", seconds)
                 name = $0; sub(/^  /, "", name); sub(/ +[-0-9.]+ s( .*)?$/, "", name)
                 printf "%s\"%s\": %s", sep, name, seconds; sep = ", " }' "$log.time")"
}

case "$what" in
  segment)
    mesh="$1" model="$2" work="$3"
    mkdir -p "$work"
    measure "$work/segment" "$patchseg" segment "$mesh" --model "$model" -o "$work/segmented.ply" "${timings[@]}"
    vertices="$(grep -o ': [0-9]* vertices' "$work/segment.out" | grep -o '[0-9]*')"
    printf '{"bench": "segment", "mesh": "%s", "vertices": %s, "wall_s": %s, "peak_rss_mib": %s, "stages_s": {%s}}\n' \
      "$mesh" "$vertices" "$wall" "$rss" "$stages"
    ;;
  preprocess)
    dataset="$1" work="$2" m="${3:-50}"
    rm -rf "$work/cache"
    mkdir -p "$work"
    measure "$work/preprocess" "$patchseg" preprocess --dataset "$dataset" --out "$work/cache" --m "$m" "${timings[@]}"
    meshes="$(grep -o 'preprocessed [0-9]*' "$work/preprocess.out" | grep -o '[0-9]*')"
    bytes="$(du -sb "$work/cache" | cut -f1)"
    rm -rf "$work/cache"
    printf '{"bench": "preprocess", "dataset": "%s", "m": %s, "meshes": %s, "wall_s": %s, "peak_rss_mib": %s, "cache_bytes": %s, "stages_s": {%s}}\n' \
      "$dataset" "$m" "$meshes" "$wall" "$rss" "$bytes" "$stages"
    ;;
  *)
    echo "bench_end_to_end.sh: unknown measurement $what (segment or preprocess)" >&2
    exit 2
    ;;
esac
