#!/usr/bin/env bash
# Pancake zoom test (paper section 3): three adiabatic SPH runs with gravity (G = 1, unit periodic
# box, total mass 1) of the tilted or the perpendicular pancake: high resolution, low resolution
# recording a sub-box of side 0.5, and the zoom of that sub-box from the high-resolution ICs,
# run by `multizoom zoom`; then the figures and the acceptance numbers.
#
# Usage: examples/pancake/run.sh tilted|perpendicular OUTDIR
#   PANCAKE_RES  small (default: 12^3 / 24^3 particles, a few minutes on two cores), medium
#                (16^3 / 32^3) or paper (25^3 / 50^3 perpendicular, 32^3 / 64^3 tilted); or
#                "LOW HIGH" (particles per side of the low- and high-resolution runs, HIGH = 2 LOW)
#   MULTIZOOM    executable to run (default: build/multizoom of this repository, built if missing)
#   THREADS      OpenMP threads (default: the OpenMP default, i.e. all cores)
#   OMP_WAIT_POLICY   default passive here: idle OpenMP threads sleep instead of spinning
# Writes OUTDIR/{highres,lowres,zoom}/snapshot_*.hdf5 (t = 0.76 tilted, 0.85 perpendicular), the
# ICs and glasses, pipeline.yaml, fig2_particles.png, fig3_velocity.png, fig4_dispersion.png and
# acceptance.txt (printed too).
set -euo pipefail

case "${1:-}" in
  tilted | perpendicular) kind=$1; shift ;;
  -h | --help | "") ;;
  *) echo "run.sh: first argument '$1': expected tilted or perpendicular" >&2; exit 2 ;;
esac
# shellcheck source=../common.sh
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
example_setup 16 "$@"
shift

case "${PANCAKE_RES:-small}" in
  small) low=12 ;;
  medium) low=16 ;;
  paper) [[ $kind == tilted ]] && low=32 || low=25 ;;
  *[0-9]\ *[0-9]) read -r low high <<<"$PANCAKE_RES" ;;
  *) echo "run.sh: PANCAKE_RES='$PANCAKE_RES': expected small, medium, paper or 'LOW HIGH'" >&2
     exit 2 ;;
esac
high=${high:-$((2 * low))}
if [[ $kind == tilted ]]; then
  t_end=0.76 center="[0.6, 0.6, 0.5]"
else
  t_end=0.85 center="[0.3333333333333333, 0.5, 0.5]"
fi
echo "pancake $kind: low resolution $low^3, high resolution $high^3, t = $t_end" >&2

cd "$out"
cp "$here"/{glass.yaml,ic.yaml,highres.yaml,lowres.yaml,zoom.yaml} .
for n in "$low" "$high"; do
  [[ -f glass_$n.hdf5 ]] ||
    "$exe" ic glass glass.yaml --set "output.file=glass_$n.hdf5" --set "glass.n_side=$n" 2>&1 |
      tail -n 2
  "$exe" ic pancake ic.yaml --set "output.file=ics_$n.hdf5" --set "pancake.glass=glass_$n.hdf5" \
    --set "pancake.case=$kind"
done

# The high-resolution reference.
"$exe" run highres.yaml "${threads[@]}" --set "ics.file=ics_$high.hdf5" \
  --set "time.end=$t_end" --set "output.times=[$t_end]"

# Low resolution recording the sub-box, then the zoom from the high-resolution ICs.
cat >pipeline.yaml <<YAML
# Written by examples/pancake/run.sh ($kind, $low^3 / $high^3).
levels:
  - config: lowres.yaml
    set: [ics.file=ics_$low.hdf5, time.end=$t_end, "output.times=[$t_end]"]
  - config: zoom.yaml
    region: {center: $center, size: 0.5}
    refine: 8            # mass ratio of the two resolutions: split inflow and ghosts
    ics: ics_$high.hdf5  # the high-resolution ICs (the paper resamples to the same resolution)
YAML
"$exe" zoom pipeline.yaml "${threads[@]}"

"$py" "$here/plot.py" "$kind" "$out" | tee acceptance.txt
