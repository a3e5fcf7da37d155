"""RPC III interop with the independent `rpc3-file` package (PyPI, imported as `rpc3`).

Both directions:
- files our writer makes (runner/study/examples/rpc3_tool.rs) read correctly with rpc3-file:
  16-bit data within half a count of the original, with the quantisation error our writer
  reports equal to the error rpc3-file reads back; float32 data bit-exact;
- files rpc3-file writes read correctly with ours: 16-bit values equal to rpc3-file's own
  integer × SCALE, float32 bit-exact.
rpc3-file's writer always puts one frame in a group (PTS_PER_FRAME = PTS_PER_GROUP), so a
file with several frames per group is also assembled here with numpy, following
rpc3-file's reader, checked to read as intended with rpc3-file, then read with ours.

Values cross between Python and Rust as text in shortest round-trip notation (exact).
"""
import os
import pathlib
import subprocess

import numpy as np
import pytest
from conftest import require
import rpc3

rpc3.progressbar = False

# rpc3-file warns when FRAMES is not a whole number of groups; the format allows it (the last
# group is stored padded) and the reading is checked below.
pytestmark = pytest.mark.filterwarnings("ignore:Partially filled last group")

ROOT = pathlib.Path(__file__).resolve().parents[2]
FULL_SCALE = 32752
F32_EPS = 2.0**-23


@pytest.fixture(scope="session")
def tool():
    """The rpc3_tool example; built in release by the test command, else built here."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = pathlib.Path(os.environ.get("RPC3_TOOL", target / "release" / "examples" / "rpc3_tool"))
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "runner-study", "--example", "rpc3_tool"], cwd=ROOT, check=True)
    return path


def run(tool, *args, ok=True):
    result = subprocess.run([str(tool), *map(str, args)], capture_output=True, text=True)
    if ok:
        assert result.returncode == 0, result.stderr
    return result


def write_text(path, dt, names, units, data):
    lines = [f"dt\t{dt!r}", "\t".join(names), "\t".join(units)]
    lines += ["\t".join(repr(float(v)) for v in row) for row in np.asarray(data).T]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def read_text(path):
    lines = path.read_text(encoding="utf-8").splitlines()
    dt = float(lines[0].split("\t")[1])
    names, units = lines[1].split("\t"), lines[2].split("\t")
    data = np.array([[float(v) for v in line.split("\t")] for line in lines[3:]]).T
    return dt, names, units, data


def parse_lines(stdout):
    report, channels = {}, []
    for line in stdout.splitlines():
        kind, *fields = line.split("\t")
        if kind in ("report", "info"):
            report[fields[0]] = fields[1]
        elif kind == "channel":
            _, name, scale, peak, max_abs, rms = fields
            channels.append(dict(name=name, scale=float(scale), peak=float(peak), max_abs=float(max_abs), rms=float(rms)))
    return report, channels


def signals(seed, n, amplitudes):
    """Smooth random signals (sums of sines with random phases) at the given peak levels."""
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    out = []
    for a in amplitudes:
        x = sum(np.sin(2 * np.pi * f * t + p) for f, p in zip(rng.uniform(0.001, 0.2, 8), rng.uniform(0, 2 * np.pi, 8)))
        out.append(a * x / np.max(np.abs(x)))
    return np.array(out)


NAMES = ["Left vertical", "right_long", "temp"]
UNITS = ["mm", "kN", "°C"]
DT = 1.0 / 64.0


@pytest.mark.parametrize(
    "data_type, pts_per_frame, frames_per_group, n",
    [
        ("short-integer", 1024, 2, 5000),  # the default layout; last group partly filled
        ("short-integer", 256, 4, 3001),  # several frames per group, odd length
        ("short-integer", 64, 1, 640),  # length an exact number of groups
        ("floating-point", 128, 8, 2500),
        ("floating-point", 2048, 1, 2048),
    ],
)
def test_our_file_reads_correctly_with_rpc3_file(tool, tmp_path, data_type, pts_per_frame, frames_per_group, n):
    x = signals(1, n, [0.01, 1.0, 300.0])
    write_text(tmp_path / "in.tsv", DT, NAMES, UNITS, x)
    out = tmp_path / "ours.drv"
    result = run(tool, "write", tmp_path / "in.tsv", out, "--data-type", data_type,
                 "--pts-per-frame", pts_per_frame, "--frames-per-group", frames_per_group)
    report, channels = parse_lines(result.stdout)

    theirs, params = rpc3.read(str(out))
    assert [c.name for c in theirs] == NAMES
    assert [c.unit for c in theirs] == UNITS
    assert all(c.dt == DT for c in theirs)
    assert params["CHANNELS"] == 3
    assert params["TIME_TYPE"] == "DRIVE"
    assert params["PTS_PER_FRAME"] == pts_per_frame
    assert params["PTS_PER_GROUP"] == pts_per_frame * frames_per_group
    assert params["FRAMES"] == -(-n // pts_per_frame) == int(report["frames"])
    assert [params[f"MAP.CHAN_{i}"] for i in (1, 2, 3)] == [1, 2, 3]

    for i, (c, orig, rep) in enumerate(zip(theirs, x, channels)):
        assert len(c.data) == n
        back = np.asarray(c.data, dtype=np.float64)
        if data_type == "floating-point":
            assert np.array_equal(back, orig.astype(np.float32).astype(np.float64)), f"channel {i}"
            continue
        scale = float(params[f"SCALE.CHAN_{i + 1}"])
        assert scale == rep["scale"] == np.max(np.abs(orig)) / FULL_SCALE
        err = back - orig
        # rpc3-file returns float32, so allow its rounding on top of half a count.
        f32 = np.max(np.abs(orig)) * F32_EPS
        assert np.max(np.abs(err)) <= scale / 2 + f32, f"channel {i}"
        assert abs(np.max(np.abs(err)) - rep["max_abs"]) <= f32
        assert abs(np.sqrt(np.mean(err**2)) - rep["rms"]) <= f32
        # Smooth signals over ~32752 counts: uniform quantisation error, rms = scale/√12.
        assert rep["rms"] == pytest.approx(scale / np.sqrt(12), rel=0.05)


@pytest.mark.parametrize("datatype, pts_per_group", [(int, 2048), (int, 512), (float, 1024)])
def test_rpc3_file_output_reads_correctly_with_ours(tool, tmp_path, datatype, pts_per_group):
    n = 4321
    x = signals(2, n, [2.5, 0.004, 1200.0])
    path = tmp_path / "theirs.rsp"
    rpc3.write(str(path), [rpc3.Channel(name=nm, unit=u, dt=DT, data=d) for nm, u, d in zip(NAMES, UNITS, x)],
               datatype=datatype, pts_per_group=pts_per_group)
    result = run(tool, "read", path, tmp_path / "out.tsv")
    info, _ = parse_lines(result.stdout)
    dt, names, units, ours = read_text(tmp_path / "out.tsv")
    assert (dt, names, units) == (DT, NAMES, UNITS)
    assert ours.shape == (3, n)
    assert info["pts_per_group"] == str(pts_per_group)

    theirs, params = rpc3.read(str(path))
    for i, orig in enumerate(x):
        if datatype is float:
            assert info["data_type"] == "FLOATING_POINT"
            assert np.array_equal(ours[i], orig.astype(np.float32).astype(np.float64))
            continue
        assert info["data_type"] == "SHORT_INTEGER"
        scale = float(params[f"SCALE.CHAN_{i + 1}"])
        assert float(info[f"scale.{i + 1}"]) == scale
        # Exactly integer × SCALE, with the integers rpc3-file stored.
        counts = np.clip(np.round(orig / scale), -FULL_SCALE, FULL_SCALE)
        assert np.array_equal(ours[i], counts * scale)
        assert np.max(np.abs(ours[i] - orig)) <= scale / 2 * (1 + 1e-9)
        # And the same as rpc3-file's own reading, up to its float32 result.
        assert np.max(np.abs(ours[i] - theirs[i].data)) <= np.max(np.abs(orig)) * F32_EPS


def test_rpc3_file_output_without_samples_key_keeps_the_padding(tool, tmp_path):
    """Without SAMPLES, a reader gets FRAMES × PTS_PER_FRAME points; rpc3-file pads with the last value."""
    n = 1000
    x = signals(3, n, [1.0])
    path = tmp_path / "nosamples.rsp"
    rpc3.write(str(path), [rpc3.Channel(name="a", unit="m", dt=DT, data=x[0])], datatype=float,
               pts_per_group=256, omit_samples_param=True)
    run(tool, "read", path, tmp_path / "out.tsv")
    _, _, _, ours = read_text(tmp_path / "out.tsv")
    assert ours.shape == (1, 1024)
    assert np.array_equal(ours[0, :n], x[0].astype(np.float32))
    assert np.all(ours[0, n:] == np.float32(x[0, -1]))


def assemble(path, x, scales, dt, pts_per_frame, pts_per_group):
    """A 16-bit RPC III file built from rpc3-file's reader's view of the layout: data shaped
    (groups, channels, PTS_PER_GROUP), header records of 32 + 96 NUL-padded bytes."""
    channels, n = x.shape
    frames = -(-n // pts_per_frame)
    groups = -(-frames // (pts_per_group // pts_per_frame))
    padded = np.concatenate([x, np.repeat(x[:, -1:], groups * pts_per_group - n, axis=1)], axis=1)
    counts = np.clip(np.round(padded / np.array(scales)[:, None]), -FULL_SCALE, FULL_SCALE).astype("<i2")
    data = counts.reshape(channels, groups, pts_per_group).swapaxes(0, 1).tobytes()
    params = [("FILE_TYPE", "TIME_HISTORY"), ("TIME_TYPE", "RESPONSE"), ("DATA_TYPE", "SHORT_INTEGER"),
              ("CHANNELS", channels), ("DELTA_T", repr(dt)), ("PTS_PER_FRAME", pts_per_frame),
              ("PTS_PER_GROUP", pts_per_group), ("FRAMES", frames), ("SAMPLES", n), ("INT_FULL_SCALE", FULL_SCALE)]
    for i in range(channels):
        params += [(f"DESC.CHAN_{i + 1}", f"hand {i}"), (f"UNITS.CHAN_{i + 1}", "mm"),
                   (f"SCALE.CHAN_{i + 1}", repr(scales[i])), (f"LOWER_LIMIT.CHAN_{i + 1}", "-1.0"),
                   (f"UPPER_LIMIT.CHAN_{i + 1}", "1.0")]
    num = len(params) + 3
    blocks = -(-num // 4)
    records = [("FORMAT", "BINARY"), ("NUM_HEADER_BLOCKS", blocks), ("NUM_PARAMS", num)] + params
    header = b"".join(k.encode().ljust(32, b"\0") + str(v).encode().ljust(96, b"\0") for k, v in records)
    path.write_bytes(header.ljust(blocks * 512, b"\0") + data)
    return counts[:, :n] * np.array(scales)[:, None]


def test_hand_assembled_multi_frame_groups_read_the_same_with_both(tool, tmp_path):
    x = signals(4, 3333, [1.0, 40.0])
    scales = [1.0 / FULL_SCALE, 40.0 / FULL_SCALE]
    path = tmp_path / "hand.rsp"
    expected = assemble(path, x, scales, DT, pts_per_frame=256, pts_per_group=1024)
    theirs, _ = rpc3.read(str(path))
    for i in range(2):  # the assembly is what rpc3-file understands
        assert np.max(np.abs(theirs[i].data - expected[i])) <= np.max(np.abs(x[i])) * F32_EPS
    result = run(tool, "read", path, tmp_path / "out.tsv")
    info, _ = parse_lines(result.stdout)
    assert (info["pts_per_frame"], info["pts_per_group"], info["frames"]) == ("256", "1024", "14")
    _, names, _, ours = read_text(tmp_path / "out.tsv")
    assert names == ["hand 0", "hand 1"]
    assert np.array_equal(ours, expected)


def test_truncated_file_is_rejected_by_both_with_a_clear_message(tool, tmp_path):
    x = signals(5, 3000, [1.0, 2.0])
    write_text(tmp_path / "in.tsv", DT, ["a", "b"], ["m", "m"], x)
    good = tmp_path / "good.rsp"
    run(tool, "write", tmp_path / "in.tsv", good)
    cut = tmp_path / "cut.rsp"
    cut.write_bytes(good.read_bytes()[:-100])
    with pytest.raises(rpc3.FileFormatError):
        rpc3.read(str(cut))
    result = run(tool, "read", cut, tmp_path / "out.tsv", ok=False)
    assert result.returncode != 0
    assert "cut.rsp" in result.stderr and "truncated data" in result.stderr


def test_files_the_runner_commands_write_read_correctly_with_rpc3_file(tmp_path):
    """`runner target --out t.rsp` (target and t.drive.drv) and the best_drive.drv of `runner
    iterate`, read with rpc3-file: names, units, dt, and values within half a count of the CSV
    records the same commands write."""
    target_dir = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    runner = pathlib.Path(os.environ.get("RUNNER_BIN", target_dir / "release" / "runner"))
    fmu = ROOT / "models" / "duffing.fmu"
    require(fmu.exists(), "models/duffing.fmu not built (cargo run --release -p fmu-pack -- duffing)")
    rig = tmp_path / "duffing.yaml"
    rig.write_text(
        f"fmu: {fmu}\nsample_rate: 64\nrecord_length: 512\n"
        "drive:\n  - { name: drive, variable: drive, unit: m, limits: { peak: 10.0, rate: 200.0 } }\n"
        "response:\n  - { name: y, variable: y, unit: m }\nparameters:\n  kp: 0.4\n"
    )

    def cli(*args, codes=(0,)):
        out = subprocess.run([str(runner), "--quiet", *map(str, args)], capture_output=True, text=True)
        assert out.returncode in codes, out.stderr
        return out

    def csv_column(path, index=1):
        lines = pathlib.Path(path).read_text().splitlines()[1:]
        return np.array([float(line.split(",")[index]) for line in lines])

    def check(rpc_path, csv_values, name, unit, time_type):
        theirs, params = rpc3.read(str(rpc_path))
        assert [(c.name, c.unit, c.dt) for c in theirs] == [(name, unit, 1.0 / 64)]
        assert params["TIME_TYPE"] == time_type
        back = np.asarray(theirs[0].data, dtype=np.float64)
        scale = float(params["SCALE.CHAN_1"])
        f32 = np.max(np.abs(csv_values)) * F32_EPS
        assert len(back) == len(csv_values)
        assert np.max(np.abs(back - csv_values)) <= scale / 2 + f32

    cli("target", "--rig", rig, "--out", tmp_path / "t.csv")
    cli("target", "--rig", rig, "--out", tmp_path / "t.rsp")
    check(tmp_path / "t.rsp", csv_column(tmp_path / "t.csv"), "y", "m", "RESPONSE")
    check(tmp_path / "t.drive.drv", csv_column(tmp_path / "t.drive.csv"), "drive", "m", "DRIVE")

    out = tmp_path / "study"
    cli("iterate", "--rig", rig, "--target", tmp_path / "t.csv", "--method", "conventional", "--runs", "3",
        "--out", out, codes=(0, 5))
    check(out / "best_drive.drv", csv_column(out / "best_drive.csv"), "drive", "m", "DRIVE")


@pytest.fixture(scope="session")
def runner_bin(tool):
    """The runner binary beside the rpc3_tool example (built by the same release build)."""
    path = tool.parent.parent / "runner"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-q", "-p", "runner", "--bin", "runner"], cwd=ROOT, check=True)
    return path


def read_record_csv(path):
    """A run record as `runner iterate` writes it: `time [s]`, then `name [unit]` columns."""
    lines = path.read_text(encoding="utf-8").splitlines()
    header = lines[0].split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]]).T
    return header, data


def test_iterate_records_and_best_drive_read_with_rpc3_file(runner_bin, tmp_path):
    # A short sysid study on the bundled Duffing rig; its best drive goes to RPC III (16-bit).
    rig = ROOT / "models" / "duffing.yaml"
    target = tmp_path / "target.csv"
    run(runner_bin, "target", "--rig", rig, "--band", "0.1:5", "--rms", "1.0", "--seed", "1", "-q", "--out", target)
    out = tmp_path / "study"
    study = run(runner_bin, "iterate", "--rig", rig, "--target", target, "--method", "sysid", "--runs", "3",
                "--tol", "0", "-q", "--out", out, ok=False)
    assert study.returncode == 5, study.stderr  # runs used up: --tol 0 is never reached

    header, best = read_record_csv(out / "best_drive.csv")
    assert header[0] == "time [s]" and header[1].startswith("drive")
    assert np.array_equal(best[0], np.arange(best.shape[1]) / 64.0)
    convergence = np.loadtxt(out / "convergence.csv", delimiter=",", skiprows=1)
    best_run = int(convergence[1:, 0][np.argmin(convergence[1:, 1])])
    _, drive = read_record_csv(out / f"drive_{best_run:03d}.csv")
    assert np.array_equal(drive[1], best[1]), "best_drive.csv is the best run's drive, as recorded"

    theirs, params = rpc3.read(str(out / "best_drive.drv"))
    assert params["TIME_TYPE"] == "DRIVE" and params["CHANNELS"] == 1
    (channel,) = theirs
    assert channel.dt == 1.0 / 64.0 and channel.unit == "m"
    back = np.asarray(channel.data, dtype=np.float64)
    assert len(back) == best.shape[1]
    scale = float(params["SCALE.CHAN_1"])
    assert scale == np.max(np.abs(best[1])) / FULL_SCALE
    # Half a count of 16-bit storage, plus rpc3-file's float32 rounding.
    assert np.max(np.abs(back - best[1])) <= scale / 2 + np.max(np.abs(best[1])) * F32_EPS


def test_iterate_rpc3_records_are_the_csv_records_as_float32(runner_bin, tmp_path):
    # `--records rpc3`: every run record also as RPC III 32-bit floats; the CSV ones stay exact.
    rig = ROOT / "models" / "duffing.yaml"
    target = tmp_path / "target.csv"
    run(runner_bin, "target", "--rig", rig, "--band", "0.1:5", "--rms", "1.0", "--seed", "1", "-q", "--out", target)
    out = tmp_path / "study"
    args = ["iterate", "--rig", rig, "--target", target, "--method", "sysid", "--tol", "0", "-q", "--out", out]
    study = run(runner_bin, *args, "--runs", "2", "--records", "rpc3", ok=False)
    assert study.returncode == 5, study.stderr
    # A resume continues only with the same records.
    refused = run(runner_bin, *args, "--runs", "3", "--resume", ok=False)
    assert refused.returncode == 1 and "records differs" in refused.stderr, refused.stderr
    study = run(runner_bin, *args, "--runs", "3", "--resume", "--records", "rpc3", ok=False)
    assert study.returncode == 5, study.stderr

    for csv_name, rpc_name, time_type in [("target.csv", "target.rsp", "RESPONSE")] + [
        (f"{kind}_{n:03d}.csv", f"{kind}_{n:03d}.{ext}", tt)
        for n in (1, 2, 3)
        for kind, ext, tt in [("drive", "drv", "DRIVE"), ("response", "rsp", "RESPONSE")]
    ]:
        header, data = read_record_csv(out / csv_name)
        theirs, params = rpc3.read(str(out / rpc_name))
        assert params["TIME_TYPE"] == time_type and params["DATA_TYPE"] == "FLOATING_POINT", rpc_name
        assert [f"{c.name} [{c.unit}]" for c in theirs] == header[1:], rpc_name
        for c, column in zip(theirs, data[1:]):
            assert c.dt == 1.0 / 64.0
            assert np.array_equal(np.asarray(c.data, dtype=np.float64), column.astype(np.float32).astype(np.float64))
