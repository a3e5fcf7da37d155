"""Every FMU this project exports, validated and simulated with fmpy, and compared with the runner.

`fmpy validate` only reads the XML, so each FMU is also simulated, twice:
- with fmpy's `simulate_fmu` (input array, explicit output_interval), which holds inputs constant
  over a step: compared with the runner in zero-order-hold mode on the outputs that do not depend
  directly on an input (fmpy records outputs before it sets the next input);
- with fmpy's low-level FMU2Slave in the runner's sample alignment (set x_i, read y_i, step), with
  and without first-order hold: compared with the runner on every output.
Agreement is required to 1e-9.
"""
import csv
import os
import pathlib
import subprocess
import tomllib

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu
import fmpy

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
RUNNER = pathlib.Path(os.environ.get("RUNNER_BIN", TARGET / "release" / "runner"))
N = 512
TOL = 1e-9

# Parameters that make each plant's run interesting (nonlinear where it can be).
SETTINGS = {
    "duffing": {"parameters": {"kp": 0.4}, "rms": 1.0},
    # Road rms 2 cm: works the damper's bump/rebound asymmetry and knee, and touches the bump stop.
    "quarter_car": {"parameters": {}, "rms": 0.02},
    # Displacement-equivalent drive like Duffing's: z saturates, the loop is wide.
    "bouc_wen": {"parameters": {}, "rms": 1.0},
    # 5 cm per actuator: the cubic corner springs stiffen by several percent.
    "two_actuator": {"parameters": {}, "rms": 0.05},
}


def is_plant(manifest):
    """A plant crate has a [package.metadata.fmu] table (as fmu-pack decides)."""
    if not manifest.exists():
        return False
    with open(manifest, "rb") as f:
        return "fmu" in tomllib.load(f).get("package", {}).get("metadata", {})


def exported_fmus():
    plants = sorted(p.name for p in (ROOT / "fmu").iterdir() if is_plant(p / "Cargo.toml"))
    return [ROOT / "models" / f"{p}.fmu" for p in plants]


def drive_signal(n, fs, rms, seed, n_inputs):
    """Smooth random drive: a sum of sines below fs/8 with random phases (fixed seed)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    out = []
    for _ in range(n_inputs):
        freqs = rng.uniform(0.1, fs / 8, 12)
        phases = rng.uniform(0, 2 * np.pi, 12)
        x = np.sum([np.sin(2 * np.pi * f * t + p) for f, p in zip(freqs, phases)], axis=0)
        out.append(rms * x / np.sqrt(np.mean(x * x)))
    return t, out


def describe(path):
    md = read_model_description(str(path))
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    fs = 1.0 / float(md.defaultExperiment.stepSize)
    state_only = set()
    for u in md.outputs:
        deps = u.dependencies
        if deps is not None and not any(d.causality == "input" for d in deps):
            state_only.add(u.variable.name)
    return md, inputs, outputs, fs, state_only


def run_runner(tmp_path, path, inputs, outputs, fs, t, drives, hold, parameters):
    rig = tmp_path / f"rig_{hold}.yaml"
    lines = [f"fmu: {path}", f"sample_rate: {fs!r}", f"record_length: {len(t)}", f"hold: {hold}", "drive:"]
    for v in inputs:
        lines.append(f"  - {{ name: {v.name}, variable: {v.name}, limits: {{ peak: 1.0e6 }} }}")
    lines.append("response:")
    for v in outputs:
        lines.append(f"  - {{ name: {v.name}, variable: {v.name} }}")
    if parameters:
        lines.append("parameters:")
        lines += [f"  {k}: {val!r}" for k, val in parameters.items()]
    rig.write_text("\n".join(lines) + "\n")
    drive_csv = tmp_path / f"drive_{hold}.csv"
    with open(drive_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + [v.name for v in inputs])
        for i in range(len(t)):
            w.writerow([repr(float(t[i]))] + [repr(float(d[i])) for d in drives])
    out_csv = tmp_path / f"response_{hold}.csv"
    subprocess.run([str(RUNNER), "--quiet", "simulate", "--rig", str(rig), "--drive", str(drive_csv), "--out", str(out_csv)], check=True)
    with open(out_csv) as f:
        rows = list(csv.reader(f))
    header = [h.split(" [")[0].strip() for h in rows[0]]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    return {name: data[:, j] for j, name in enumerate(header)}


def low_level(path, md, inputs, outputs, fs, drives, parameters, first_order):
    """fmpy's FMU2Slave in the runner's alignment: at t_i set x_i (and slope), read y_i, step."""
    unzipdir = fmpy.extract(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="lowlevel")
    fmu.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    types = {v.name: v.type for v in md.modelVariables}
    for k, val in parameters.items():
        if types[k] == "Integer":
            fmu.setInteger([vr[k]], [int(val)])
        else:
            fmu.setReal([vr[k]], [float(val)])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    n = len(drives[0])
    h = 1.0 / fs
    in_vrs = [vr[v.name] for v in inputs]
    out_vrs = [vr[v.name] for v in outputs]
    res = np.zeros((n, len(outputs)))
    for i in range(n):
        fmu.setReal(in_vrs, [float(d[i]) for d in drives])
        if first_order:
            # The runner's first-order hold: slope to the next sample, wrapping at the record end.
            fmu.setRealInputDerivatives(in_vrs, [1] * len(in_vrs), [float((d[(i + 1) % n] - d[i]) * fs) for d in drives])
        res[i] = fmu.getReal(out_vrs)
        fmu.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
    fmu.terminate()
    fmu.freeInstance()
    return {v.name: res[:, j] for j, v in enumerate(outputs)}


def assert_close(name, a, b):
    scale = max(1.0, float(np.max(np.abs(b))))
    err = float(np.max(np.abs(a - b)))
    assert err <= TOL * scale, f"{name}: max deviation {err:.3e} (scale {scale:.3e})"


@pytest.fixture(params=exported_fmus(), ids=lambda p: p.stem)
def fmu_path(request):
    path = request.param
    assert path.exists(), f"{path} was not built: run `cargo run -p fmu-pack --release`"
    return path


def test_validate_reports_no_problems(fmu_path):
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "\n".join(problems)


def test_simulate_fmu_matches_runner_zero_order_hold(fmu_path, tmp_path):
    md, inputs, outputs, fs, state_only = describe(fmu_path)
    settings = SETTINGS.get(fmu_path.stem, {})
    params = settings.get("parameters", {})
    t, drives = drive_signal(N, fs, settings.get("rms", 1.0), 7, len(inputs))
    signal = np.array(list(zip(t, *drives)), dtype=[("time", np.float64)] + [(v.name, np.float64) for v in inputs])
    result = simulate_fmu(
        str(fmu_path),
        start_values=params,
        input=signal,
        output=[v.name for v in outputs],
        output_interval=1.0 / fs,
        stop_time=(N - 1) / fs,
    )
    ours = run_runner(tmp_path, fmu_path, inputs, outputs, fs, t, drives, "zoh", params)
    assert len(result) == N
    assert np.allclose(result["time"], t, atol=1e-12)
    compared = [v.name for v in outputs if v.name in state_only]
    assert compared, "no output without direct feedthrough to compare"
    for name in compared:
        assert_close(name, ours[name], result[name])
        assert np.max(np.abs(result[name])) > 0, f"{name} stayed zero: the comparison would prove nothing"


@pytest.mark.parametrize("first_order", [False, True], ids=["zoh", "foh"])
def test_low_level_fmpy_matches_runner_on_all_outputs(fmu_path, tmp_path, first_order):
    md, inputs, outputs, fs, _ = describe(fmu_path)
    settings = SETTINGS.get(fmu_path.stem, {})
    params = settings.get("parameters", {})
    t, drives = drive_signal(N, fs, settings.get("rms", 1.0), 11, len(inputs))
    ref = low_level(fmu_path, md, inputs, outputs, fs, drives, params, first_order)
    ours = run_runner(tmp_path, fmu_path, inputs, outputs, fs, t, drives, "foh" if first_order else "zoh", params)
    for v in outputs:
        assert_close(v.name, ours[v.name], ref[v.name])
