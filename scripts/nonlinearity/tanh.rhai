// Saturating spring: q(y) = f_max · tanh(y / y_s).
// Stiffness f_max / y_s near zero, saturating at ±f_max (displacement units, relative to k).
// Nonlinear in y_s: fitted by Levenberg–Marquardt.

fn params() {
    #{ f_max: 0.1, y_s: 1.0 }
}

fn q(y, p) {
    p.f_max * tanh(y / p.y_s)
}

fn dq(y, p) {
    let t = tanh(y / p.y_s);
    p.f_max / p.y_s * (1.0 - t * t)
}
