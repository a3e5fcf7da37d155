// Piecewise-linear (bilinear) stiffness, symmetric about y = 0:
//   q(y) = k1 y                                 for |y| <= y0,
//   q(y) = sign(y) (k1 y0 + k2 (|y| − y0))      for |y| >  y0.
// k1, k2 are stiffness ratios relative to the linear spring k; y0 > 0 is the breakpoint.
// Nonlinear in y0: fitted by Levenberg–Marquardt (start y0 inside the range of the data).

fn params() {
    #{ k1: 0.0, k2: 0.0, y0: 0.5 }
}

fn q(y, p) {
    let a = abs(y);
    if a <= p.y0 {
        p.k1 * y
    } else {
        let s = if y < 0.0 { -1.0 } else { 1.0 };
        s * (p.k1 * p.y0 + p.k2 * (a - p.y0))
    }
}

fn dq(y, p) {
    if abs(y) <= p.y0 { p.k1 } else { p.k2 }
}
