#!/bin/sh
# Issue 30: the seed studies at the quick's resolution (mesh level 2, members >= 1.5 cells
# across, 250 iterations at most), one rank a run, two lanes at once on the shared machine.
#   sh bench/seed_studies.sh a|b   (OUT: /work/bench-out-studies or $OUT)
# The machine runs four to six other solvers beside these (a level-2 run of the example costs
# ~8-10 min wall here), so within the session the breadth and height sweeps are 0.7, 1.0, 1.3
# (scale 1.0 shared with the length sweep in one store), not Table 7's seven: B7=1 gives all
# seven (resumable: finished runs come from the store).
# Lane a: the length sweep (seven scales), then height and breadth into the same folder (one
# store, OUT/dims-length: scale 1.0 is one run), then the grid check at level 1 (scale 1.0),
# then the ROV-1000 head optimization with the Fig. 24 wake planes (ten evaluations: three
# Latin-hypercube points, seven by expected improvement; BUDGET=12 for the verb's default; mesh
# level 1 with members >= 1.5 cells, the skid at level 6 as the Table 10 grid check).
# Lane b: breadth 0.7 (own store), Table 10 at 2 kn (level 2), its grid check at 2 kn on
# level 1, Table 10 at 1, 2, 3 kn with the grid check's interval. The report and figures:
#   python bench/seed_studies.py --out $OUT
# (sh bench/seed_studies.sh report: the same, and the payload figures with the grid interval)
set -e
OUT=${OUT:-/work/bench-out-studies}
T7=0.7,0.8,0.9,1.0,1.1,1.2,1.3
Q="--member-cells 1.5 --max-iterations 250"
run() { echo "== $(date -u +%H:%M:%S) $*"; nice -n 10 "$@"; echo "== $(date -u +%H:%M:%S) done"; }
# the mesh audit at level 2 refused the ROV-1000's skid (87 % of its x silhouette at snappy
# level 4, the member-aware level): refined one level, and the level-1 grid check keeps the
# skid's absolute cell size (level 6 on a background twice as coarse)
SKID="--refine-kind skid=5"
SKID1="--refine-kind skid=6"
BH=${B7:+$T7}
BH=${BH:-0.7,1.0,1.3}
# breadth 0.7 ran first in its own store (OUT/dims-breadth, the second lane's first run);
# bench/seed_studies.py merges it with these
BB=${B7:+$T7}
BB=${BB:-1.0,1.3}
case "$1" in
a-rest)  # lane a after its height sweep (the session's restart point; b-rest has the grid check)
  run python3 bench/study_dimensions.py --out "$OUT/dims-length" --mesh 2 $Q --vary breadth --scales $BB --once
  run python3 -m rovhydro.cli optimize run examples/rov1000.toml --param param1=0:30 \
      --param param2=0:0.332 --block-only --budget "${BUDGET:-10}" --n-initial 3 --mesh 1 $Q $SKID1 \
      --max-buoyancy-loss 0.03 --wake-planes 0.25,0.5,1,2 --np 1 --no-progress --out "$OUT/optimize"
  ;;
b-rest)  # lane b after Table 10
  run python3 bench/study_dimensions.py --out "$OUT/dims-level1" --mesh 1 $Q --vary length --scales 1.0 --once
  ;;
a)
  run python3 bench/study_dimensions.py --out "$OUT/dims-length" --mesh 2 $Q --vary length --scales $T7 --once
  run python3 bench/study_dimensions.py --out "$OUT/dims-length" --mesh 2 $Q --vary height --scales $BH --once
  run python3 bench/study_dimensions.py --out "$OUT/dims-length" --mesh 2 $Q --vary breadth --scales $BB --once
  run python3 bench/study_dimensions.py --out "$OUT/dims-level1" --mesh 1 $Q --vary length --scales 1.0 --once
  run python3 -m rovhydro.cli optimize run examples/rov1000.toml --param param1=0:30 \
      --param param2=0:0.332 --block-only --budget "${BUDGET:-10}" --n-initial 3 --mesh 1 $Q $SKID1 \
      --max-buoyancy-loss 0.03 --wake-planes 0.25,0.5,1,2 --np 1 --no-progress --out "$OUT/optimize"
  ;;
b)
  run python3 bench/study_payload.py --out "$OUT/payload" --mesh 2 $Q $SKID --speeds-kn 2 --no-figures
  run python3 bench/study_payload.py --out "$OUT/payload-level1" --mesh 1 $Q $SKID1 --speeds-kn 2 --no-figures
  run python3 bench/study_payload.py --out "$OUT/payload" --mesh 2 $Q $SKID --speeds-kn 1,2,3 \
      --grid-out "$OUT/payload-level1" --grid-mesh 1 --grid-refine-kind skid=6 --grid-speed-kn 2
  ;;
report)
  python3 bench/study_payload.py --out "$OUT/payload" --mesh 2 $Q $SKID --speeds-kn 1,2,3 \
      --grid-out "$OUT/payload-level1" --grid-mesh 1 --grid-refine-kind skid=6 --grid-speed-kn 2
  python3 bench/seed_studies.py --out "$OUT"
  ;;
esac
