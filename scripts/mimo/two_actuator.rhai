// The two-actuator rig (models/two_actuator.yaml: 2 drives, 2 responses, cubic corner springs):
// a target from per-channel band noise, the FRF matrix, and the four MIMO strategies, with the
// error per run tabulated as in the paper's tables. Measured at run 9 (drive rms 0.03 m):
// conventional 0.065%, Broyden 0.129%, sysid 0.041%, inverse 0.064%, the numbers of `runner iterate`.
//   runner run scripts/mimo/two_actuator.rhai [--set level=0.03] [--set runs=9]
let level = setting("level", 0.03);
let runs = setting("runs", 9);
let band = [0.1, 6.0];

let r = rig("models/two_actuator.yaml");
heading("MIMO iteration on the two-actuator rig");
settings(#{ "rig": r.path, "drives": `${r.drives}`, "responses": `${r.responses}`, "sample rate": `${r.fs} Hz`,
            "record": `${r.n} samples`, "band": `${band[0]}–${band[1]} Hz`, "drive rms per channel": level });

// Target: drive channel c gets band noise of seed 1 + c (as `runner target`).
let drive = band_noise(r, #{ lo: band[0], hi: band[1], rms: level, seed: 1 });
let target = simulate(r, drive);

// FRF matrices: at the target level for conventional, Broyden and G; at a tenth for sysid's C̃.
let full = measure_frf(r, #{ lo: band[0], hi: band[1], rms: level, seed: 1000 });
let low = measure_frf(r, #{ lo: band[0], hi: band[1], rms: 0.1 * level, seed: 1000 });
table("FRF matrices (rational 3/4 fit per entry)", ["level", "rms", "worst condition", "min multiple coherence", "worst fit residual"],
      [["full", level, full.condition_max, full.coherence_min, full.residual],
       ["low", 0.1 * level, low.condition_max, low.coherence_min, low.residual]]);
write_frf("frf_full.csv", full.frf);
plot_frf("frf_full.svg", full.frf);
figure("FRF matrix at the full level: |H| per entry (raw H1 and fit), multiple coherence, condition number.",
    "frf_full.svg");

// Sysid: q_i(y) = Σ_j q_ij(y_j), cubic, fitted to 5 averaged runs of per-channel noise at the target level.
let id = identify(r, low.frf, band_noise(r, #{ lo: band[0], hi: band[1], rms: level, seed: 99 }), #{ degree: 3 });
let rows = [];
for d in r.drives {
    for y in r.responses {
        let a = id.coefficients[d][y];
        rows.push([d, y, a[0], a[1], a[2], a[3]]);
    }
}
table(`identified q (residual rms ${fmt(id.residual, 6)})`, ["drive", "response", "a0", "a1", "a2", "a3"], rows);

let strategies = [conventional(full.frf), broyden(full.frf), sysid(low.frf, id.nonlinearity), inverse(full.frf)];
let results = [];
for s in strategies {
    results.push(iterate(r, target, s, #{ gain: 0.5, runs: runs, tol: 0.0 }));
}

let header = ["run"];
for out in results { header.push(`${out.strategy} %`); }
let rows = [];
for k in 0..=runs {
    let row = [k];
    for out in results { row.push(if k < out.errors.len() { out.errors[k] } else { () }); }
    rows.push(row);
}
table("fractional error per run (rms over y_front, y_rear of the channel errors), λ = 0.5", header, rows);

let rows = [];
for out in results {
    rows.push([out.strategy, out.outcome, out.best_run, out.best_error, out.channel_errors.y_front[out.best_run],
               out.channel_errors.y_rear[out.best_run], error_percent(target, simulate(r, out.best_drive))]);
}
table("best runs", ["strategy", "outcome", "best run", "error %", "y_front %", "y_rear %", "replayed %"], rows);

plot_convergence("convergence.svg", "two-actuator rig, λ = 0.5", results);
figure("Fractional error against run, the four MIMO strategies.", "convergence.svg");
let best = results[2];
write_record("best_drive_sysid.csv", best.best_drive);
plot_time("time.svg", "sysid: target and achieved", #{ window: [0.0, 8.0],
    responses: [#{ label: "y_front target", signal: target.y_front, dashed: true },
                #{ label: "y_front achieved", signal: best.best_response.y_front }],
    drives: [#{ label: "drive_front", signal: best.best_drive.drive_front },
             #{ label: "drive_rear", signal: best.best_drive.drive_rear }] });
figure("Target and achieved y_front, and the sysid best drives.", "time.svg");
write_report("MIMO iteration on the two-actuator rig");
let summary = #{};
for out in results { summary[out.strategy] = out.errors; }
summary
