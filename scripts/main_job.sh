#!/usr/bin/env bash
# The main job, the flagship comparison on the default scene: set up and build, make a static DEM
# packing (N = 8000, ν = 0.68, LSD, FIRE), put every force source on its six walls and analyse all
# of them with both cell estimators (H3's table and verdicts), draw the paper's figures for the
# DEM walls (H2: force PDF fit, pressure PDFs, σ_P(R), n(δ), C(r)), and answer the sensor-design question.
# Outputs under out/main/ (OUT=... to change); out/main/index.md lists them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
OUT=${OUT:-out/main}
SEED=${SEED:-1}
THREADS=${THREADS:-$(nproc)}
B=build/bin
mkdir -p "$OUT"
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
echo "== 4/4 sensor design: +-5 % at 95 % and +-10 % at 90 %" >&2
$B/granforce design-cell --from "$DEM" --tolerance 0.05 --confidence 0.95 --r-max 6 --seed "$SEED" \
  --out "$OUT/design-5pct-95"
$B/granforce design-cell --from "$DEM" --tolerance 0.10 --confidence 0.90 --r-max 6 --seed "$SEED" \
  --out "$OUT/design-10pct-90"
cat > "$OUT/index.md" <<MD
# granforce main job (seed $SEED)
- DEM packing: $DEM/ (summary.json, wall-*.csv, contacts.csv, packing.dump for OVITO, packing.vtk)
- The paper's figures and the anomaly's verdicts (H2): [h2/report.md](h2/report.md)
- Every source on the DEM walls, both estimators, verdicts: [h3/report.md](h3/report.md) ([table](h3/table.md), h3/exponents.png)
- DEM walls, paper cells: analysis-paper/cells.png (n against δ, σ_P against R*), analysis-paper/correlation.png (1 - C(r))
- DEM walls, independent cells: analysis-independent/cells.png
- Sensor design: design-5pct-95/summary.json, design-10pct-90/summary.json
MD
echo "main job: done in $(( $(date +%s) - start )) s (after the build); index: $OUT/index.md" >&2
