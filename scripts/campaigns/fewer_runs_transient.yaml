# Fewer rig runs, transient mode (targets and runs from rest): how many of 30 targets reach 0.5%
# within 9 runs at k' = 0.4 (README, "Fewer runs").
#   runner campaign run scripts/campaigns/fewer_runs_transient.yaml --out out/fewer_runs_transient
name: fewer-runs-transient
description: >-
  Transient mode: targets made from rest by white periodic noise 0.1–5 Hz at drive rms 1.0,
  k' = 0.4, λ = 0.5; a study converged when its error fell below 0.5% within 9 runs (the
  divergence guard off, so every study runs until it converges).
runs: 9
tol: 0.005
divergence_runs: 9
grids:
  - rig: ../../models/duffing.yaml
    parameters: { kp: 0.4 }
    target: { seeds: { from: 1, count: 30 }, rms: 1.0 }
    method: [sysid+transient, sysid+transient+settling-tail, sysid+adaptive+transient, hybrid+transient, hybrid+adaptive+transient]
    frf_seed: 1000
