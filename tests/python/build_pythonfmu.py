"""Builds the third-party test FMU with pythonfmu: models/HardeningOscillator.fmu by default.

Usage: .venv/bin/python tests/python/build_pythonfmu.py [--dest DIR]
"""
import argparse
import pathlib
import sys

from pythonfmu.builder import FmuBuilder

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--dest", default=str(ROOT / "models"), help="directory for the .fmu")
    args = parser.parse_args()
    dest = pathlib.Path(args.dest)
    dest.mkdir(parents=True, exist_ok=True)
    fmu = FmuBuilder.build_FMU(HERE / "hardening_oscillator.py", dest=dest)
    print(fmu)
    return 0


if __name__ == "__main__":
    sys.exit(main())
