"""Every FMI 3.0 FMU this project exports (`models/<plant>.fmi3.fmu`), validated and simulated
with fmpy, and compared with the runner, as test_exported_fmus.py does for FMI 2.0:
- fmpy `validate` reports no problems (it checks the XML against the FMI 3.0 schema);
- fmpy's `simulate_fmu` (input array, inputs held over a step) agrees with the runner in
  zero-order-hold mode on the outputs without direct feedthrough;
- fmpy's low-level FMU3Slave in the runner's sample alignment (set x_i and, for the first-order
  hold, the slope input der(x), read y_i, step) agrees with the runner on every output.
Agreement is required to 1e-9. The runner's 2.0 and 3.0 responses are compared (to 1e-12) in
runner/cli/tests/cli/fmi3.rs.
"""
import numpy as np
import pytest
import fmpy
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from test_exported_fmus import N, ROOT, SETTINGS, assert_close, drive_signal, is_plant, run_runner


def exported_fmus3():
    plants = sorted(p.name for p in (ROOT / "fmu").iterdir() if is_plant(p / "Cargo.toml"))
    return [ROOT / "models" / f"{p}.fmi3.fmu" for p in plants]


def plant(path):
    return path.name.removesuffix(".fmi3.fmu")


def describe3(path):
    """Drive inputs (not the slope inputs), their slopes, outputs, sample rate, state-only outputs."""
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0"
    slope_of = {v.derivative.name: v for v in md.modelVariables if v.causality == "input" and v.derivative is not None}
    inputs = [v for v in md.modelVariables if v.causality == "input" and v.derivative is None]
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    fs = 1.0 / float(md.defaultExperiment.stepSize)
    state_only = {u.variable.name for u in md.outputs if u.dependencies is not None and not any(d.causality == "input" for d in u.dependencies)}
    return md, inputs, [slope_of[v.name] for v in inputs], outputs, fs, state_only


def low_level3(path, md, inputs, slopes, outputs, fs, drives, parameters, first_order):
    """fmpy's FMU3Slave in the runner's alignment: at t_i set x_i (and der(x)), read y_i, step."""
    unzipdir = fmpy.extract(str(path))
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="lowlevel3")
    fmu.instantiate()
    var = {v.name: v for v in md.modelVariables}
    for k, val in parameters.items():
        if var[k].type == "Int32":
            fmu.setInt32([var[k].valueReference], [int(val)])
        else:
            fmu.setFloat64([var[k].valueReference], [float(val)])
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    n = len(drives[0])
    h = 1.0 / fs
    in_vrs = [v.valueReference for v in inputs]
    slope_vrs = [v.valueReference for v in slopes]
    out_vrs = [v.valueReference for v in outputs]
    res = np.zeros((n, len(outputs)))
    for i in range(n):
        fmu.setFloat64(in_vrs, [float(d[i]) for d in drives])
        if first_order:
            # the runner's first-order hold: slope to the next sample, wrapping at the record end
            fmu.setFloat64(slope_vrs, [float((d[(i + 1) % n] - d[i]) * fs) for d in drives])
        res[i] = fmu.getFloat64(out_vrs)
        event, terminate, early, last = fmu.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
        assert not (event or terminate or early) and abs(last - (i + 1) * h) < 1e-12
    fmu.terminate()
    fmu.freeInstance()
    return {v.name: res[:, j] for j, v in enumerate(outputs)}


@pytest.fixture(params=exported_fmus3(), ids=plant)
def fmu3_path(request):
    path = request.param
    assert path.exists(), f"{path} was not built: run `cargo run -p fmu-pack --release`"
    return path


def test_validate_reports_no_problems_on_fmi3(fmu3_path):
    problems = validate_fmu(str(fmu3_path))
    assert problems == [], "\n".join(problems)


def test_simulate_fmu_matches_runner_zero_order_hold_on_fmi3(fmu3_path, tmp_path):
    md, inputs, _, outputs, fs, state_only = describe3(fmu3_path)
    settings = SETTINGS.get(plant(fmu3_path), {})
    params = settings.get("parameters", {})
    t, drives = drive_signal(N, fs, settings.get("rms", 1.0), 7, len(inputs))
    signal = np.array(list(zip(t, *drives)), dtype=[("time", np.float64)] + [(v.name, np.float64) for v in inputs])
    result = simulate_fmu(
        str(fmu3_path),
        start_values=params,
        input=signal,
        output=[v.name for v in outputs],
        output_interval=1.0 / fs,
        stop_time=(N - 1) / fs,
    )
    ours = run_runner(tmp_path, fmu3_path, inputs, outputs, fs, t, drives, "zoh", params)
    assert len(result) == N
    assert np.allclose(result["time"], t, atol=1e-12)
    compared = [v.name for v in outputs if v.name in state_only]
    assert compared, "no output without direct feedthrough to compare"
    for name in compared:
        assert_close(name, ours[name], result[name])
        assert np.max(np.abs(result[name])) > 0, f"{name} stayed zero: the comparison would prove nothing"


@pytest.mark.parametrize("first_order", [False, True], ids=["zoh", "foh"])
def test_low_level_fmpy_matches_runner_on_all_outputs_of_fmi3(fmu3_path, tmp_path, first_order):
    md, inputs, slopes, outputs, fs, _ = describe3(fmu3_path)
    settings = SETTINGS.get(plant(fmu3_path), {})
    params = settings.get("parameters", {})
    t, drives = drive_signal(N, fs, settings.get("rms", 1.0), 11, len(inputs))
    ref = low_level3(fmu3_path, md, inputs, slopes, outputs, fs, drives, params, first_order)
    ours = run_runner(tmp_path, fmu3_path, inputs, outputs, fs, t, drives, "foh" if first_order else "zoh", params)
    for v in outputs:
        assert_close(v.name, ours[v.name], ref[v.name])
    assert any(np.max(np.abs(ref[v.name])) > 0 for v in outputs), "every output stayed zero: the comparison would prove nothing"
