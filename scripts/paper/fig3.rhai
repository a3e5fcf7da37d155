// Fig. 3: conventional and Broyden iterations at k' = 0.3, λ = 0.5, no noise.
// C_h is the smoothed FRF measured at the operating level (rms 1.0, 10 frames). The study is
// not tuned to make them converge (DESIGN.md note 6); runs continue past growing errors.

let seed = setting("target_seed", 1);
let r = rig(setting("rig_file", "models/duffing.yaml"), #{ kp: 0.3 });
let target = simulate(r, band_noise(r, #{ lo: 0.1, hi: 5.0, rms: 1.0, seed: seed }));
let full = measure_frf(r, #{ rms: 1.0, frames: 10, seed: 1000 });
let options = #{ gain: 0.5, runs: 12, tol: 0.0, divergence_runs: 100 };

heading("Fig. 3: conventional and Broyden, k' = 0.3, λ = 0.5, no noise");
let series = [];
for s in [["conventional", conventional(full.frf)], ["broyden", broyden(full.frf)]] {
    let o = options;
    o.label = `${s[0]} λ=0.5`;
    o.dir = `fig3/${s[0]}`;
    let out = iterate(r, target, s[1], o);
    series.push(out);
    print(`${out.label}: stop ${out.stop}, best ${fmt(out.best_error, 2)}% at run ${out.best_run}`);
}
let rows = [];
for s in series {
    let row = [s.label];
    for e in s.errors { row.push(fmt(e, 2)); }
    while row.len() < 14 { row.push("-"); }
    rows.push(row);
}
let header = ["runs"];
for i in 0..=12 { header.push(`${i}`); }
table("Fig. 3 data: % error per run, k' = 0.3, λ = 0.5 (paper: both converge)", header, rows);
// The fate at k' = 0.3 depends on the target realisation (runner/core/tests/numerics/iterate_conventional.rs):
// report it for six target seeds instead of choosing one that converges.
let fates = [];
for other in 1..=6 {
    let t = simulate(r, band_noise(r, #{ lo: 0.1, hi: 5.0, rms: 1.0, seed: other }));
    let c = iterate(r, t, conventional(full.frf), #{ gain: 0.5, runs: 12, tol: 0.0, divergence_runs: 100, dir: `fig3/seeds/conventional-${other}` });
    let b = iterate(r, t, broyden(full.frf), #{ gain: 0.5, runs: 12, tol: 0.0, divergence_runs: 100, dir: `fig3/seeds/broyden-${other}` });
    fates.push([`target seed ${other}`, fmt(c.errors[1], 2), fmt(c.best_error, 2), fmt(c.errors[c.errors.len() - 1], 2), fmt(b.best_error, 2), fmt(b.errors[b.errors.len() - 1], 2)]);
}
table("Fig. 3, realisation dependence at k' = 0.3, λ = 0.5 (C_h from the seed-1000 FRF frames): % error",
    ["target", "run 1", "conv. best", "conv. last", "Broyden best", "Broyden last"], fates);
plot_convergence("fig3.svg", "Fig. 3: k' = 0.3, gain 0.5, no noise", series);
figure("Fig. 3: fractional error against run, conventional and Broyden, k' = 0.3, λ = 0.5", "fig3.svg");
series
