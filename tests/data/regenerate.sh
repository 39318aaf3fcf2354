#!/usr/bin/env bash
# Makes the recordings under tests/data/ again (tests/data/README.md says when): each is a short coupled run with
# one OpenMP thread, of which only the case it ran (case.toml) and its interface recording (interface.h5, deflated
# with h5repack) are kept. Usage: tests/data/regenerate.sh [NAME ...]   (no name: all of them)
set -euo pipefail
DATA="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$DATA/../.." && pwd)"
# The fluid's answer depends on the thread count (OpenMP reductions), which a run does not record; the tests replay
# with one thread, so the recordings are made with one.
export OMP_NUM_THREADS=1

record() {  # NAME CASE --set ...: run CASE's variant into a scratch folder, keep case.toml and interface.h5
  local name="$1" case="$2"
  shift 2
  local scratch
  scratch="$(mktemp -d)"
  "$ROOT/mpsfem" run "$ROOT/$case" --output "$scratch/$name" --set "run.name=$name" "$@"
  rm -rf "${DATA:?}/$name"
  mkdir -p "$DATA/$name"
  cp "$scratch/$name/case.toml" "$DATA/$name/case.toml"
  h5repack -f GZIP=9 "$scratch/$name/interface.h5" "$DATA/$name/interface.h5"
  rm -rf "$scratch"
  echo "tests/data/$name: $(du -sh "$DATA/$name" | cut -f1)"
}

wanted() { [ ${#NAMES[@]} -eq 0 ] || [[ " ${NAMES[*]} " == *" $1 "* ]]; }
NAMES=("$@")

# The MPS fluid and the beam FEM, implicit: the hydrostatic plate at l0 = 0.05 m (800 particles), 6 windows.
if wanted hydrostatic_plate_coarse; then
  record hydrostatic_plate_coarse cases/hydrostatic_plate.toml \
    --set fluid.spacing=0.05 --set time.dt=1e-3 --set time.end=0.024 --set fluid.output_every=1000
fi
# The fake fluid with an added mass twice the plate's and the beam FEM, implicit, 10 windows; the fluid cannot take
# window 3's second pass (a failed pass, then a gentler motion).
if wanted fake_plate_implicit; then
  record fake_plate_implicit structure-fem/tests/cases/clamped_plate_static.toml \
    --set time.end=0.05 --set time.dt=1e-3 --set coupling.substeps=5 --set coupling.scheme=implicit \
    --set fluid.fake.spacing=0.04 --set fluid.fake.added_mass=100.0 --set fluid.fake.p0=1000.0 \
    --set fluid.fake.frequency=20.0 --set 'fluid.fake.fail_passes=[[3, 2]]'
fi
