# Wheels for Linux (x86_64, aarch64; manylinux2014), macOS (x86_64, arm64) and Windows (x64),
# one abi3 wheel per platform for CPython >= 3.10, and the sdist. Each wheel is then tested by
# scripts/test_wheel.sh on the oldest and the newest supported CPython, in an environment
# without a Rust toolchain; the sdist is built into a wheel once to show it is complete.
name: wheels

on:
  push:
    branches: [main]
    tags: ["v*"]
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

env:
  # The tag of the Linux wheels: glibc >= 2.17 (RHEL 8/9, Ubuntu 20.04+, Debian 11+).
  MANYLINUX: "2014"

jobs:
  linux:
    runs-on: ubuntu-24.04
    strategy:
      matrix:
        target: [x86_64, aarch64]
    steps:
      - uses: actions/checkout@v6
      - name: Build the wheel
        uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.target }}
          manylinux: ${{ env.MANYLINUX }}
          args: --release --locked --out dist
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-linux-${{ matrix.target }}
          path: dist/*.whl
          if-no-files-found: error

  macos:
    runs-on: ${{ matrix.platform.runner }}
    strategy:
      matrix:
        platform:
          - runner: macos-15-intel
            target: x86_64
          - runner: macos-latest
            target: aarch64
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.10"
      - name: Build the wheel
        uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.platform.target }}
          args: --release --locked --out dist
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-macos-${{ matrix.platform.target }}
          path: dist/*.whl
          if-no-files-found: error

  windows:
    runs-on: windows-latest
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.10"
          architecture: x64
      - name: Build the wheel
        uses: PyO3/maturin-action@v1
        with:
          target: x64
          args: --release --locked --out dist
      - uses: actions/upload-artifact@v6
        with:
          name: wheels-windows-x64
          path: dist/*.whl
          if-no-files-found: error

  sdist:
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v6
      - name: Build the sdist
        uses: PyO3/maturin-action@v1
        with:
          command: sdist
          args: --out dist
      - uses: actions/setup-python@v6
        with:
          python-version: "3.10"
      - name: Build a wheel from the sdist (with the runner's Rust toolchain)
        shell: bash
        run: python -m pip wheel --no-deps --wheel-dir sdist-wheel dist/*.tar.gz
      - uses: actions/upload-artifact@v6
        with:
          name: sdist
          path: dist/*.tar.gz
          if-no-files-found: error

  test-linux:
    needs: [linux, sdist]
    runs-on: ${{ matrix.platform.runner }}
    strategy:
      fail-fast: false
      matrix:
        platform:
          - runner: ubuntu-24.04
            target: x86_64
          - runner: ubuntu-24.04-arm
            target: aarch64
        python: ["3.10", "3.14"]
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: ${{ matrix.python }}
      - uses: actions/download-artifact@v7
        with:
          name: wheels-linux-${{ matrix.platform.target }}
          path: dist
      - uses: actions/download-artifact@v7
        with:
          name: sdist
          path: dist
      - name: Test the wheel without Rust
        shell: bash
        run: PYTHON=python bash scripts/test_wheel.sh

  # The x86_64 wheel on the oldest glibc its tag promises: the manylinux2014 image (CentOS 7,
  # glibc 2.17, no Rust) with its CPython 3.10, run through docker by hand because the
  # actions themselves need a newer glibc than the image has.
  test-linux-glibc-2-17:
    needs: [linux, sdist]
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v6
      - uses: actions/download-artifact@v7
        with:
          name: wheels-linux-x86_64
          path: dist
      - uses: actions/download-artifact@v7
        with:
          name: sdist
          path: dist
      - name: Test the wheel in quay.io/pypa/manylinux2014_x86_64
        run: >
          docker run --rm -v "$PWD:/io" -w /io
          -e PYTHON=/opt/python/cp310-cp310/bin/python
          quay.io/pypa/manylinux2014_x86_64 bash scripts/test_wheel.sh

  test-macos:
    needs: [macos, sdist]
    runs-on: ${{ matrix.platform.runner }}
    strategy:
      fail-fast: false
      matrix:
        platform:
          - runner: macos-15-intel
            target: x86_64
          - runner: macos-latest
            target: aarch64
        python: ["3.10", "3.14"]
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: ${{ matrix.python }}
      - uses: actions/download-artifact@v7
        with:
          name: wheels-macos-${{ matrix.platform.target }}
          path: dist
      - uses: actions/download-artifact@v7
        with:
          name: sdist
          path: dist
      - name: Test the wheel without Rust
        shell: bash
        run: PYTHON=python bash scripts/test_wheel.sh

  test-windows:
    needs: [windows, sdist]
    runs-on: windows-latest
    strategy:
      fail-fast: false
      matrix:
        python: ["3.10", "3.14"]
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: ${{ matrix.python }}
          architecture: x64
      - uses: actions/download-artifact@v7
        with:
          name: wheels-windows-x64
          path: dist
      - uses: actions/download-artifact@v7
        with:
          name: sdist
          path: dist
      - name: Test the wheel without Rust
        shell: bash
        run: PYTHON=python bash scripts/test_wheel.sh
