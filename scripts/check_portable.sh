#!/usr/bin/env bash
# Runs the numerically sensitive tests twice: with OpenBLAS forced to its Haswell kernels
# (FMA, 256-bit: what a Zen 2 or a Haswell-class Intel picks) and with the Rust core
# forced to its portable loops (BOGIE_RS_PORTABLE=1 instead of its AVX2 kernels). Fails
# if either run fails. The tolerances are rounding bounds, so both must pass on any x86-64
# processor; this shows two of the kernel choices on the machine at hand.
#
# The files, and why they are the sensitive ones:
#   test_simd_kernels.py  the AVX2 kernels and the portable loops give bitwise equal maps,
#                         critical speeds and eigenvalues (child processes, both settings)
#   test_reference.py     the NumPy reference on its own: expm, eigenvalues, bisection
#                         (OpenBLAS's matrix products and LAPACK)
#   test_model.py         the core's eigenvalues against LAPACK's, eigenvalue by eigenvalue
#   test_stability.py     critical speeds and Hopf points against the reference's
#                         eigenvalue bisection (boundary rounding bounds)
#   test_maps.py          maps against the reference, and bitwise against single calls
#                         (the lockstep kernels)
#   test_nonlinear.py     the Kalker model: eigenvalues, critical speeds, RK4 runs
#   test_simulate.py      expm-based and eigendecomposition-based responses
#   test_sensitivity.py   exact derivatives against finite differences of V_cr and f
#   test_properties.py    hypothesis over the whole parameter domain against the reference
#
# Usage: scripts/check_portable.sh [extra pytest arguments]   (PYTHON overrides python3)
set -euo pipefail

cd "$(dirname "$0")/.."
python="${PYTHON:-python3}"
files=(
    tests/test_simd_kernels.py
    tests/test_reference.py
    tests/test_model.py
    tests/test_stability.py
    tests/test_maps.py
    tests/test_nonlinear.py
    tests/test_simulate.py
    tests/test_sensitivity.py
    tests/test_properties.py
)
for f in "${files[@]}"; do
    [[ -f "$f" ]] || { echo "check_portable.sh: missing $f" >&2; exit 2; }
done

# Where the machine itself sets OPENBLAS_CORETYPE (some processors need it: older OpenBLAS
# builds crash or compute wrongly with the kernels they would pick), that setting stands and
# the first run uses it; elsewhere the first run forces the Haswell kernels, which need AVX2
# and FMA.
if [[ -n "${OPENBLAS_CORETYPE:-}" ]]; then
    coretype=$OPENBLAS_CORETYPE
    echo "== OPENBLAS_CORETYPE=$coretype, as set by this machine (Rust kernels as detected) =="
elif grep -qw avx2 /proc/cpuinfo 2>/dev/null && grep -qw fma /proc/cpuinfo 2>/dev/null; then
    coretype=Haswell
    echo "== OPENBLAS_CORETYPE=Haswell (Rust kernels as detected) =="
else
    echo "check_portable.sh: this processor has no AVX2 and FMA, so OpenBLAS's Haswell" \
        "kernels cannot run here" >&2
    exit 2
fi
env -u BOGIE_RS_PORTABLE OPENBLAS_CORETYPE="$coretype" \
    "$python" -m pytest -q -p no:cacheprovider "${files[@]}" "$@"

echo "== BOGIE_RS_PORTABLE=1 (Rust portable loops, OpenBLAS as detected) =="
# The Rust tests too: where the crate is already built (after the README's test command)
# this costs about a second.
if command -v cargo >/dev/null 2>&1; then
    BOGIE_RS_PORTABLE=1 cargo test --release -q
fi
BOGIE_RS_PORTABLE=1 "$python" -m pytest -q -p no:cacheprovider "${files[@]}" "$@"
