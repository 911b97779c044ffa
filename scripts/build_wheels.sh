#!/usr/bin/env bash
# Builds the distribution files into dist/: one abi3 wheel for this platform (CPython >= 3.10,
# any minor version) and the sdist.
#
# On Linux the wheel is linked with zig against an old glibc so that it carries a manylinux
# tag the common distributions accept (RHEL 8/9, Ubuntu 20.04 and later, Debian 11 and later),
# whatever glibc this machine has; maturin checks the tag (its auditwheel check) before it
# writes the wheel. Elsewhere (macOS, Windows) the wheel is built natively.
#
# Needs Python >= 3.10 with pip and a Rust toolchain (cargo). maturin and zig come from PyPI
# into a build environment under target/, so nothing is installed into your own environment.
#
# Environment:
#   MANYLINUX          the Linux tag (default manylinux2014, i.e. glibc >= 2.17)
#   CARGO_TARGET_DIR   cargo's build directory (default target/wheel, apart from the
#                      directory that `pip install` and `cargo test` use)
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
manylinux=${MANYLINUX:-manylinux2014}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target/wheel}
tools=$CARGO_TARGET_DIR/build-tools

echo "== build tools (maturin, zig) from PyPI into $tools"
if [ ! -x "$tools/bin/python" ] && [ ! -x "$tools/Scripts/python.exe" ]; then
    "$python" -m venv "$tools"
fi
if [ -x "$tools/bin/python" ]; then tools_bin=$tools/bin; else tools_bin=$tools/Scripts; fi
tools_py=$tools_bin/python
# First on PATH: maturin finds zig as `python -m ziglang` of the python on PATH.
export PATH=$tools_bin:$PATH
"$tools_py" -m pip install --quiet --upgrade "maturin[zig]>=1.16,<2" "auditwheel>=6"
"$tools_py" -m maturin --version
"$tools_py" -m ziglang version 2>/dev/null | sed 's/^/zig /' || true

mkdir -p dist
version=$(sed -n 's/^version = "\(.*\)"$/\1/p' Cargo.toml | head -n 1)
echo "== bogie_rs $version: wheel for $(uname -s) $(uname -m)"
# Only this version's files are replaced; older ones in dist/ are left alone.
rm -f dist/bogie_rs-"$version"-*.whl dist/bogie_rs-"$version".tar.gz

# --auditwheel check: refuse (rather than repair) a wheel whose library needs more than the tag.
args=(build --release --locked --auditwheel check --out dist)
if [ "$(uname -s)" = Linux ]; then
    args+=(--zig --compatibility "$manylinux")
fi
start=$SECONDS
"$tools_py" -m maturin "${args[@]}"
echo "wheel built in $((SECONDS - start)) s"
if [ "$(uname -s)" = Linux ]; then
    # A second opinion on the tag: the highest glibc symbol versions the library needs.
    "$tools_py" -m auditwheel show dist/bogie_rs-"$version"-*linux*.whl
fi

echo "== sdist"
"$tools_py" -m maturin sdist --out dist

echo "== built"
for f in dist/bogie_rs-"$version"-*.whl dist/bogie_rs-"$version".tar.gz; do
    printf '%8s  %s\n' "$(du -h "$f" | cut -f1)" "$f"
done
