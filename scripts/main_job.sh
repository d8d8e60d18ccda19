#!/usr/bin/env bash
# The main job, the flagship comparison on the default scene: set up and build, make a static DEM
# packing (N = 8000, ν = 0.68, LSD, FIRE), put every force source on its six walls and analyse all
# of them with both cell estimators (H3's table and verdicts), draw the paper's figures for the
# DEM walls (H2: force PDF fit, pressure PDFs, σ_P(R), n(δ), C(r)), and answer the sensor-design question:
# on the cube by extrapolation, and directly (measured coverage) on a periodic slab.
# Why the slab is 100 x 100 x 12 r_max (N = 41 559 at ν = 0.68, 2 x ~4300 wall contacts): a periodic
# wall has no edges, so every contact is a centre and R*_max reaches half the period (50). A direct
# answer needs the grid to reach the cell with room for the interval's realisations (--r-max 35
# here: at 25, some realisations of the ±5 %/95 % answer had not reached the confidence and its
# interval's lower end fell to 0), and the cell, up to its interval's upper end, should cover less
# than the 10 % of a wall that design-cell flags. Measured (seed 1; intervals drawn with
# minimum-image fields on the periodic walls): ±5 %/95 % at R* = 13.5 [10.8, 16.2], 5.7 % of a
# wall, and at the upper end a cell's area is pi 16.2^2 / 100^2 = 8.3 % of the wall. (Before b673fcc
# the start left a lateral density gradient in slabs, which inflated that answer to R* = 19.25,
# 12 % of a wall.) The slab's
# DEM takes about 47 s on this 2-core machine; it is cached after the first run.
# Outputs under out/main/ (OUT=... to change); out/main/index.md lists them. Packings are cached in
# $OUT/packings/<tag> (the tag names N, ν, law, relaxation, seed, box and periodicity).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
OUT=${OUT:-out/main}
SEED=${SEED:-1}
THREADS=${THREADS:-$(nproc)}
B=build/bin
mkdir -p "$OUT/slab"
start=$(date +%s)

echo "== 1/4 DEM packing (N = 8000, nu = 0.68, LSD, FIRE) and the paper's figures (H2)" >&2
# H2 makes (or reuses) the packing in $OUT/packings/<packing_tag>/, the files `granforce dem`
# writes (dump and VTK included), and draws Figs. 1, 5-8 with its verdicts.
$B/h2_dem_anomaly --cache "$OUT/packings" --seed "$SEED" --threads "$THREADS" --out "$OUT/h2"
# h2 names the directory it used (dem/packing_dir.h packing_tag); nothing here rebuilds the name.
DEM=$(cat "$OUT/h2/packing-dir.txt")
[ -f "$DEM/wall-z1.csv" ] || { echo "main job: no DEM walls in $DEM" >&2; exit 1; }
echo "== 2/4 every source on the DEM walls, both estimators (H3)" >&2
$B/h3_surrogates --from "$DEM" --seed "$SEED" --out "$OUT/h3"
echo "== 3/4 granforce analyze on the DEM walls, both estimators" >&2
for cells in paper independent; do
  $B/granforce analyze "$DEM"/wall-*.csv --r-min 1 --r-max 6 --r-step 0.25 --alpha 0 --cells $cells \
    --seed "$SEED" --corr-max 14 --null shuffle,fixed-sum,iid,grf --out "$OUT/analysis-$cells"
done
echo "== 4/5 sensor design on the cube: +-5 % at 95 % and +-10 % at 90 %" >&2
$B/granforce design-cell --from "$DEM" --tolerance 0.05 --confidence 0.95 --r-max 6 --seed "$SEED" \
  --out "$OUT/design-5pct-95"
$B/granforce design-cell --from "$DEM" --tolerance 0.10 --confidence 0.90 --r-max 6 --seed "$SEED" \
  --out "$OUT/design-10pct-90"
echo "== 5/5 periodic slab 100 x 100 x 12 (N = 41559): analyze to R* = 20, sensor design by measured coverage" >&2
# The same scene as studies::main_job_slab (study_support/study_packings.h), which H9 and H10 make.
SLAB_OPTS=(--box 100,100,12 --periodic xy --volume-fraction 0.68 --seed "$SEED" --threads "$THREADS")
SLAB="$OUT/packings/$($B/granforce dem "${SLAB_OPTS[@]}" --print-tag)"
if [ ! -f "$SLAB/summary.json" ]; then
  $B/granforce dem "${SLAB_OPTS[@]}" --out "$SLAB"
fi
$B/granforce analyze "$SLAB"/wall-z0.csv "$SLAB"/wall-z1.csv --r-min 1 --r-max 20 --r-step 0.25 --alpha 0 \
  --cells paper --seed "$SEED" --corr-max 20 --null shuffle --out "$OUT/slab/analysis-paper" > "$OUT/slab-analysis.txt"
for q in "0.05 0.95 5pct-95" "0.10 0.90 10pct-90"; do
  set -- $q
  $B/granforce design-cell --from "$SLAB" --tolerance "$1" --confidence "$2" --r-max 35 --seed "$SEED" \
    --out "$OUT/slab/design-$3" > "$OUT/slab-design-$3.txt"
done
# Why the slab's design intervals are flagged: the split of its walls' cell variance (H10).
$B/h10_variance_sources --from "$SLAB" --seed "$SEED" --out "$OUT/slab/variance-sources" > /dev/null
cat > "$OUT/index.md" <<MD
# granforce main job (seed $SEED)
- DEM packing: $DEM/ (summary.json, wall-*.csv, contacts.csv, packing.dump for OVITO, packing.vtk)
- The paper's figures and the anomaly's verdicts (H2): [h2/report.md](h2/report.md)
- Every source on the DEM walls, both estimators, verdicts: [h3/report.md](h3/report.md) ([table](h3/table.md), h3/exponents.png)
- DEM walls, paper cells: analysis-paper/cells.png (n against δ, σ_P against R*), analysis-paper/correlation.png (1 - C(r))
- DEM walls, independent cells: analysis-independent/cells.png
- Sensor design on the cube (power law, extrapolated and flagged): design-5pct-95/summary.json, design-10pct-90/summary.json
- Periodic slab: $SLAB/ (walls z0, z1); analysis to R* = 20 with the shuffle null: [slab/analysis-paper/summary.json](slab/analysis-paper/summary.json)
- What the slab's cell variance is made of (geometry, own, correlation, coupling) against the shuffle and the interval model on the same positions (H10): [slab/variance-sources/report.md](slab/variance-sources/report.md)
- Sensor design on the slab, answered directly by measured coverage (slab/design-*/summary.json):

\`\`\`
$(cat "$OUT/slab-design-5pct-95.txt")

$(cat "$OUT/slab-design-10pct-90.txt")
\`\`\`
MD
echo "main job: done in $(( $(date +%s) - start )) s (after the build); index: $OUT/index.md" >&2
