# A third-party rig: the pythonfmu oscillator built by tests/python/build_pythonfmu.py.
# pythonfmu FMUs cannot interpolate inputs, so hold: auto means zero-order hold with the drive
# advanced by half a sample.
fmu: HardeningOscillator.fmu
sample_rate: 50
record_length: 500
hold: auto
drive:
  - { name: force, variable: force_in, unit: N, limits: { peak: 3.0, rate: 400.0 } }
response:
  - { name: displacement, variable: position, unit: m }
  - { name: velocity, variable: speed, unit: m/s }
parameters:
  hardening: 2.0
  drag: 0.5
