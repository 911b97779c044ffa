# Developer targets; CI runs `.ci/run`, which runs the README's test command and then the
# portability, site and wheel checks below.
.PHONY: install test lint fmt bench docs docs-serve wheel portable

install:
	python3 -m pip install -v ".[test]"

test: install
	cargo test --release
	python3 -m pytest

lint:
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo clippy --features python -- -D warnings
	ruff check python tests benches scripts docs/*.py
	ruff format --check python tests benches scripts docs/*.py

fmt:
	cargo fmt --all
	ruff format python tests benches scripts docs/*.py

bench: install
	python3 benches/bench_core.py

# The numerically sensitive tests under OpenBLAS's Haswell kernels, then with the portable
# Rust loops (BOGIE_RS_PORTABLE=1).
portable:
	bash scripts/check_portable.sh

# The documentation site into site/, strict: a warning or an example that raises fails it.
docs:
	bash scripts/build_docs.sh

docs-serve:
	python3 -m mkdocs serve

# The abi3 wheel and the sdist into dist/, then both tested in a fresh environment without Rust.
wheel:
	bash scripts/build_wheels.sh
	bash scripts/test_wheel.sh
