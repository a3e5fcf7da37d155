# The bundled two-actuator rig (2 drives, 2 responses): a beam on two actuators with cubic
# corner springs, exported by `fmu-pack two_actuator`. Modes at 2.0 and 3.9 Hz; the MIMO study
# (runner/core/tests/numerics/mimo_two_actuator.rs) uses fs = 64 Hz, N = 2048, band 0.1–6 Hz, drive rms 0.03 m:
#   runner target --rig models/two_actuator.yaml --band 0.1:6 --rms 0.03 --out t.csv
#   runner iterate --rig models/two_actuator.yaml --target t.csv --band 0.1:6 --method conventional --out it
fmu: two_actuator.fmu
sample_rate: 64
record_length: 2048
hold: auto
# The slowest free motion (heave) decays as exp(-2.2 t): the start is forgotten to rounding
# (1e-16) after 17 s. 64 s keeps the standard record's two lead-in periods (2 × 32 s) and
# shortens a long record's lead-in from two whole records to 64 s.
settling_time: 64
drive:
  # actuator stroke and velocity; the study's drives (rms 0.03 m) peak near 0.1 m
  - { name: drive_front, variable: drive_front, unit: m, limits: { peak: 0.5, rate: 10.0 } }
  - { name: drive_rear, variable: drive_rear, unit: m, limits: { peak: 0.5, rate: 10.0 } }
response:
  - { name: y_front, variable: y_front, unit: m }
  - { name: y_rear, variable: y_rear, unit: m }
parameters:
  kp_front: 20.0
  kp_rear: 20.0
