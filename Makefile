# Developer targets; CI runs `.ci/run`, which runs the README's test command.
.PHONY: install test lint fmt bench

install:
	python3 -m pip install ".[test]"

test: install
	cargo test --release
	python3 -m pytest

lint:
	cargo fmt --all -- --check
	cargo clippy --all-targets -- -D warnings
	cargo clippy --features python -- -D warnings
	ruff check python tests benches
	ruff format --check python tests benches

fmt:
	cargo fmt --all
	ruff format python tests benches

bench: install
	python3 benches/bench_core.py
