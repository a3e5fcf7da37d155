// Cubic polynomial restoring term, the paper's eq. (19):
//   x − C̃y = q(y) = a0 + a1 y + a2 y² + a3 y³.
// Linear in its parameters: fitted by linear least squares on the basis [1, y, y², y³].
// For the Duffing rig of eq. (9), a3 = k' and a0 = a1 = a2 = 0.

fn params() {
    #{ a0: 0.0, a1: 0.0, a2: 0.0, a3: 0.0 }
}

fn basis(y) {
    let y2 = y * y;
    [1.0, y, y2, y2 * y]
}

fn dbasis(y) {
    [0.0, 1.0, 2.0 * y, 3.0 * y * y]
}

fn q(y, p) {
    p.a0 + y * (p.a1 + y * (p.a2 + y * p.a3))
}

fn dq(y, p) {
    p.a1 + y * (2.0 * p.a2 + 3.0 * y * p.a3)
}
