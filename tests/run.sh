#!/usr/bin/env bash
# The test command (README): set-up, build, package every FMU, then all Rust and Python tests.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

bash tests/setup.sh --python
cargo build --release --workspace --all-targets
cargo run --release -q -p fmu-pack
cargo test --release --workspace
.venv/bin/python -m pytest tests/python -q -p no:cacheprovider
