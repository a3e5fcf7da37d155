// The quarter car (models/quarter_car.yaml: road → body_acc, travel; 1 drive, 2 responses):
// the 2 × 1 FRF matrix and the MIMO strategies at a road rms of 5 mm. Sysid's static
// polynomials of the responses cannot represent the asymmetric damper (a function of travel
// rate), so it is expected to fail here; sysid_rate fits polynomials of travel and its rate
// instead (identify option rate_of); G = Sxy Syy⁺ is the exact inverse seen through both
// responses. Measured at run 9, 5 mm: conventional 0.353%, Broyden 0.119%, inverse 0.096%,
// sysid_rate 2.57%, sysid diverges; at --set level=0.01 only inverse converges (0.078%;
// conventional 50%, Broyden 13.7%).
//   runner run scripts/mimo/quarter_car.rhai [--set level=0.005] [--set runs=9]
let level = setting("level", 0.005);
let runs = setting("runs", 9);
let band = [0.5, 15.0];
let fit = #{ num_order: 4, den_order: 4 };

let r = rig("models/quarter_car.yaml");
heading("MIMO iteration on the quarter car");
settings(#{ "rig": r.path, "drive": `${r.drives}`, "responses": `${r.responses}`, "sample rate": `${r.fs} Hz`,
            "record": `${r.n} samples`, "band": `${band[0]}–${band[1]} Hz`, "road rms": level });

// One drive: band_noise gives one Signal; the target is the map of both responses.
let target = simulate(r, band_noise(r, #{ lo: band[0], hi: band[1], rms: level, seed: 1 }));
let full = measure_frf(r, #{ lo: band[0], hi: band[1], rms: level, seed: 1000 } + fit);
let low = measure_frf(r, #{ lo: band[0], hi: band[1], rms: 0.1 * level, seed: 1000 } + fit);
table("FRF matrices (rational 4/4 fit per entry)", ["level", "rms", "min multiple coherence", "worst fit residual"],
      [["full", level, full.coherence_min, full.residual], ["low", 0.1 * level, low.coherence_min, low.residual]]);
let ident_drive = band_noise(r, #{ lo: band[0], hi: band[1], rms: level, seed: 99 });
let id = identify(r, low.frf, ident_drive, #{ degree: 3 });
let id_rate = identify(r, low.frf, ident_drive, #{ degree: 3, rate_of: "travel" });

let strategies = #{ conventional: conventional(full.frf), broyden: broyden(full.frf),
                    sysid: sysid(low.frf, id.nonlinearity), inverse: inverse(full.frf),
                    sysid_rate: sysid(low.frf, id_rate.nonlinearity) };
let results = [];
for name in ["conventional", "broyden", "sysid", "inverse", "sysid_rate"] {
    results.push(iterate(r, target, strategies[name], #{ gain: 0.5, runs: runs, tol: 0.0, label: name }));
}
let header = ["run"];
for out in results { header.push(`${out.label} %`); }
let rows = [];
for k in 0..=runs {
    let row = [k];
    for out in results { row.push(if k < out.errors.len() { out.errors[k] } else { () }); }
    rows.push(row);
}
table("fractional error per run (rms over body_acc, travel of the channel errors), λ = 0.5", header, rows);
let rows = [];
for out in results {
    rows.push([out.label, out.outcome, out.best_run, out.best_error, out.channel_errors.body_acc[out.best_run],
               out.channel_errors.travel[out.best_run]]);
}
table("best runs", ["strategy", "outcome", "best run", "error %", "body_acc %", "travel %"], rows);
plot_convergence("convergence.svg", "quarter car, road rms 5 mm, λ = 0.5", results);
figure("Fractional error against run, the MIMO strategies.", "convergence.svg");
write_report("MIMO iteration on the quarter car");
let summary = #{};
for out in results { summary[out.label] = out.errors; }
summary
