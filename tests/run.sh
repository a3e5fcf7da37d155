#!/usr/bin/env bash
# The test command (README): set-up, build, package every FMU, then all Rust and Python tests.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
# Strict: a test whose input (a packed FMU, the venv, chromium) is missing fails instead of
# skipping (runner/rig/tests/rig/skip_support, tests/python/conftest.py); everything is set up below.
export CI=1

bash tests/setup.sh --python
cargo build --release --workspace --all-targets
cargo run --release -q -p fmu-pack
cargo test --release --workspace
# The plants' C-ABI tests need the exported fmi2* functions: feature `export`, which is off by
# default so that several plants can be linked into one test binary. Export builds use a target
# directory of their own, as fmu-pack's do (cargo names a plant's lib files without a hash, so
# the two variants would overwrite each other).
export_target="${CARGO_TARGET_DIR:-target}/fmu-export"
for dir in fmu/*/; do
  plant=$(basename "$dir")
  if [ -f "$dir/Cargo.toml" ] && [ -f "$dir/tests/abi.rs" ]; then
    cargo test --release -q -p "$plant" --features export --test abi --target-dir "$export_target"
  fi
done
# The FMI 3.0 C-ABI tests: feature `export-fmi3`, in fmu-pack's 3.0 target directory.
export3_target="${CARGO_TARGET_DIR:-target}/fmu-export3"
for dir in fmu/*/; do
  plant=$(basename "$dir")
  if [ -f "$dir/Cargo.toml" ] && [ -f "$dir/tests/abi3.rs" ]; then
    cargo test --release -q -p "$plant" --features export-fmi3 --test abi3 --target-dir "$export3_target"
  fi
done
.venv/bin/python -m pytest tests/python -q -rs -p no:cacheprovider
# A campaign as a Slurm array job on a one-node cluster started here (needs root).
bash tests/setup.sh --slurm
bash tests/slurm/campaign_array.sh
