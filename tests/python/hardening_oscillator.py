"""A third-party rig model exported with pythonfmu (not our exporter): a hardening-spring
oscillator with quadratic damping,

    mass * q'' + damping * q' + drag * q' |q'| + stiffness * q (1 + hardening * q^2) = stiffness * force_in,

integrated with RK4 (16 substeps per communication step), the input held constant over a step
(pythonfmu FMUs cannot interpolate inputs). Its variable names are its own, so it has its own
rig file, models/hardening_oscillator.yaml.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class HardeningOscillator(Fmi2Slave):
    author = "runner interop tests"
    description = "Hardening-spring oscillator with quadratic damping (pythonfmu)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.mass = 2.0
        self.damping = 1.5
        self.drag = 0.3
        self.stiffness = 80.0
        self.hardening = 1.0
        self.force_in = 0.0
        self.position = 0.0
        self.speed = 0.0
        for name in ("mass", "damping", "drag", "stiffness", "hardening"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("force_in", causality=Fmi2Causality.input))
        self.register_variable(Real("position", causality=Fmi2Causality.output))
        self.register_variable(Real("speed", causality=Fmi2Causality.output))

    def _accel(self, q, v):
        spring = self.stiffness * q * (1.0 + self.hardening * q * q)
        return (self.stiffness * self.force_in - self.damping * v - self.drag * v * abs(v) - spring) / self.mass

    def do_step(self, current_time, step_size):
        n = 16
        dt = step_size / n
        q, v = self.position, self.speed
        for _ in range(n):
            k1q, k1v = v, self._accel(q, v)
            k2q, k2v = v + 0.5 * dt * k1v, self._accel(q + 0.5 * dt * k1q, v + 0.5 * dt * k1v)
            k3q, k3v = v + 0.5 * dt * k2v, self._accel(q + 0.5 * dt * k2q, v + 0.5 * dt * k2v)
            k4q, k4v = v + dt * k3v, self._accel(q + dt * k3q, v + dt * k3v)
            q += dt / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q)
            v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        self.position, self.speed = q, v
        return True
