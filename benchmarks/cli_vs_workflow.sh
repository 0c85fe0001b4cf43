#!/bin/sh
# The CLI against the workflow on the same pairs (issue 26): 4 TOSCA_r pairs of 8 shapes, both
# bases, GT, NO17 and ZoomOut (no landmarks), each side a whole process from nothing, the two
# in turn (A B A B ...), RUNS times each; prints every run's wall and CPU seconds (GNU time),
# then the medians. A: one `pcgau match` call per pair, the README's command for a pair with
# every basis and method (each basis and the descriptors computed once per call). B: the
# workflow's default target (`snakemake -c2`: maps, tables, figures, the 3D view) in a fresh
# folder. Record the load average before and after; rerun a measurement made under load.
#
#   PCGAU_DATA=../shared/data sh benchmarks/cli_vs_workflow.sh [RUNS] [WORK_FOLDER]
set -eu
PAIRS="dog0:dog1 centaur0:centaur1 wolf0:wolf1 david0:david1"
REPO=$(cd "$(dirname "$0")/.." && pwd)
if [ "${1:-}" = cli ]; then  # one side, in the folder $2 (the script calls itself under GNU time)
    WORK=$2; rm -rf "$WORK/cli" && mkdir -p "$WORK/cli"
    for p in $PAIRS; do
        a=${p%:*} b=${p#*:}
        pcgau match "$WORK/data/$a.off" "$WORK/data/$b.off" --basis pcgau lb --method gt no17 zoomout \
            --correspondence "$WORK/data/$a.vts" "$WORK/data/$b.vts" -o "$WORK/cli/$a-$b"_{basis}_{method}.txt
    done
    exit 0
elif [ "${1:-}" = workflow ]; then
    WORK=$2; rm -rf "$WORK/wf" && mkdir -p "$WORK/wf"
    exec snakemake -s "$REPO/Snakefile" -c2 --directory "$WORK/wf" --configfile "$WORK/config.yaml" -q
fi
RUNS=${1:-5}
WORK=${2:-$(mktemp -d)}
DATA=$(cd "${PCGAU_DATA:-$REPO/../shared/data}" && pwd)/tosca_r
mkdir -p "$WORK/data"
for p in $PAIRS; do
    for s in ${p%:*} ${p#*:}; do
        ln -sf "$DATA/$s.off" "$DATA/$s.vts" "$WORK/data/"
    done
done
cat > "$WORK/config.yaml" <<YAML
datasets:
  synthetic: {enabled: false}
  tosca4:
    meshes: "$WORK/data/*.off"
    correspondence: vts
    landmarks: null
    pairs: [$(for p in $PAIRS; do printf '[%s, %s], ' "${p%:*}" "${p#*:}"; done | sed 's/, $//')]
YAML
timed() {  # side: one line "side wall W cpu C"
    /usr/bin/time -f "$1 %e %U %S" -o "$WORK/time.txt" sh "$0" "$1" "$WORK" >/dev/null 2>&1
    awk '{printf "%s wall %.2f cpu %.2f\n", $1, $2, $3 + $4}' "$WORK/time.txt"
}
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
timed cli > /dev/null  # one warm-up run of each, not counted
timed workflow > /dev/null
i=0
while [ $i -lt "$RUNS" ]; do
    timed cli
    timed workflow
    i=$((i + 1))
done | tee "$WORK/runs.txt"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
for side in cli workflow; do
    grep "^$side " "$WORK/runs.txt" | awk '{print $3}' | sort -n |
        awk -v s=$side '{a[NR] = $1} END {printf "%s: median wall %.2f s (range %.2f-%.2f)\n", s, a[int((NR + 1) / 2)], a[1], a[NR]}'
done
