# The bundled quarter car (base excitation: 1 drive, 2 responses), exported by
# `fmu-pack quarter_car`. Body mode ≈ 1.2 Hz, wheel hop ≈ 12 Hz; the MIMO study
# (runner/core/tests/numerics/mimo_quarter_car.rs) uses fs = 128 Hz, N = 4096, road band 0.5–15 Hz, road rms
# 5 mm (conventional, broyden) to 10 mm (inverse), rational 4/4 fits:
#   runner target --rig models/quarter_car.yaml --band 0.5:15 --rms 0.005 --out road.csv
#   runner iterate --rig models/quarter_car.yaml --target road.csv --band 0.5:15 --fit-num 4 --fit-den 4 \
#     --method conventional --out it
fmu: quarter_car.fmu
sample_rate: 128
record_length: 4096
hold: auto
drive:
  # road (actuator) displacement under the tyre
  - { name: road, variable: road, unit: m, limits: { peak: 0.1, rate: 5.0 } }
response:
  - { name: body_acc, variable: body_acc, unit: m/s2 }
  - { name: travel, variable: travel, unit: m }
