"""Independent numpy reference for the pythonfmu HardeningOscillator: the same equation,
integrated with RK4 at 256 substeps per sample (the FMU uses 16), no FMI involved.

The drive is held constant over each sample interval, as the runner does for an FMU that cannot
interpolate inputs. With --hold auto the held value is the drive advanced by half a sample: for
the transient (from rest) run this reference models, the degree-7 polynomial through 8 samples
around t_i + h/2 (moved inside the record at its ends), fitted here with numpy's polyfit.

Usage: oscillator_reference.py --drive in.csv --out out.csv --hold zoh|auto [--param name=value ...]
"""
import argparse
import csv

import numpy as np

DEFAULTS = {"mass": 2.0, "damping": 1.5, "drag": 0.3, "stiffness": 80.0, "hardening": 1.0}


def half_sample_advance(x, points=8):
    n = len(x)
    points = min(points, n)
    out = np.empty(n)
    for i in range(n):
        start = min(max(i + 1 - points // 2, 0), n - points)
        nodes = np.arange(points, dtype=float)
        coef = np.polynomial.polynomial.polyfit(nodes, x[start : start + points], points - 1)
        out[i] = np.polynomial.polynomial.polyval(i - start + 0.5, coef)
    return out


def simulate(force, fs, p, substeps=256):
    def accel(q, v, f):
        spring = p["stiffness"] * q * (1.0 + p["hardening"] * q * q)
        return (p["stiffness"] * f - p["damping"] * v - p["drag"] * v * abs(v) - spring) / p["mass"]

    dt = 1.0 / fs / substeps
    q = v = 0.0
    out = np.zeros((len(force), 2))
    for i, f in enumerate(force):
        out[i] = q, v
        for _ in range(substeps):
            k1q, k1v = v, accel(q, v, f)
            k2q, k2v = v + 0.5 * dt * k1v, accel(q + 0.5 * dt * k1q, v + 0.5 * dt * k1v, f)
            k3q, k3v = v + 0.5 * dt * k2v, accel(q + 0.5 * dt * k2q, v + 0.5 * dt * k2v, f)
            k4q, k4v = v + dt * k3v, accel(q + dt * k3q, v + dt * k3v, f)
            q += dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q)
            v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--drive", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--hold", choices=["zoh", "auto"], required=True)
    ap.add_argument("--param", action="append", default=[])
    args = ap.parse_args()
    params = dict(DEFAULTS)
    for item in args.param:
        name, value = item.split("=")
        params[name] = float(value)
    with open(args.drive) as f:
        rows = list(csv.reader(f))[1:]
    t = np.array([float(r[0]) for r in rows])
    x = np.array([float(r[1]) for r in rows])
    fs = 1.0 / (t[1] - t[0])
    held = half_sample_advance(x) if args.hold == "auto" else x
    out = simulate(held, fs, params)
    with open(args.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "displacement", "velocity"])
        for ti, (q, v) in zip(t, out):
            w.writerow([repr(float(ti)), repr(float(q)), repr(float(v))])


if __name__ == "__main__":
    main()
