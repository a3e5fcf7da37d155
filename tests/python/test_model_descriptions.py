"""The runner's model-description corpus (runner/rig/tests/rig/model_descriptions/) against fmpy's validation.

The goal is that the runner accepts every co-simulation model description fmpy's validation accepts
(`fmpy validate`: schema, names, model structure). Each corpus file is checked with fmpy and, zipped as
an FMU, with `runner info`:
- accepted/: fmpy accepts, the runner accepts;
- tolerated/: the runner accepts (with warnings); fmpy may refuse;
- refused/: the runner refuses; fmpy refuses too, except for the files in STRICTER, where the runner
  is stricter on purpose.
"""
import os
import pathlib
import subprocess
import zipfile

import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
RUNNER = pathlib.Path(os.environ.get("RUNNER_BIN", TARGET / "release" / "runner"))
CORPUS = ROOT / "runner" / "rig" / "tests" / "rig" / "model_descriptions"

# Valid for fmpy, refused by the runner, and why.
STRICTER = {
    "binary_path.xml": "modelIdentifier '../r' would load a binary from outside binaries/linux64",
    "dependency_out_of_range.xml": "indices start at 1; fmpy reads dependency 0 as the last variable",
    "inf_start.xml": "xs:double allows INF, but no simulation can start from it",
    "nan_start.xml": "xs:double allows NaN, but no simulation can start from it",
    "settable_alias.xml": "two parameters share a value reference: setting one would set the other",
}


def files(kind):
    found = sorted((CORPUS / kind).glob("*.xml"))
    assert found, f"no corpus files in {CORPUS / kind}"
    return found


def fmpy_problems(path):
    """None if fmpy's validation (as `fmpy validate` runs it) accepts the file, else its problems."""
    try:
        read_model_description(str(path), validate=True, validate_variable_names=True, validate_model_structure=True)
        return None
    except Exception as e:  # fmpy raises ValidationError, or whatever its reader trips over
        return str(getattr(e, "problems", e))


def runner_info(path, tmp_path):
    fmu = tmp_path / (path.stem + ".fmu")
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(path, "modelDescription.xml")
    return subprocess.run([str(RUNNER), "info", str(fmu)], capture_output=True, text=True)


@pytest.mark.parametrize("path", files("accepted"), ids=lambda p: p.name)
def test_accepted_by_fmpy_and_the_runner(path, tmp_path):
    assert fmpy_problems(path) is None, fmpy_problems(path)
    run = runner_info(path, tmp_path)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("path", files("tolerated"), ids=lambda p: p.name)
def test_tolerated_by_the_runner(path, tmp_path):
    run = runner_info(path, tmp_path)
    assert run.returncode == 0, run.stderr
    assert "Warnings (tolerated):" in run.stdout or "warning:" not in path.read_text()


@pytest.mark.parametrize("path", files("refused"), ids=lambda p: p.name)
def test_refused_by_the_runner_and_fmpy_unless_stricter_on_purpose(path, tmp_path):
    run = runner_info(path, tmp_path)
    assert run.returncode == 1, run.stdout
    problems = fmpy_problems(path)
    if path.name in STRICTER:
        assert problems is None, f"fmpy refuses {path.name} now ({problems}); drop it from STRICTER"
    else:
        assert problems is not None, f"fmpy accepts {path.name}; the runner must too, or list it in STRICTER"
