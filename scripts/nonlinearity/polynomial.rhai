// Polynomial restoring term of chosen degree: q(y) = Σ_{k=0..degree} a_k y^k.
// The caller sets the integer constant `degree` (for example 5). Parameters a0 .. a<degree>.
// Linear in its parameters: fitted by linear least squares.

fn params() {
    if type_of(degree) != "i64" || degree < 0 || degree > 20 {
        throw `polynomial.rhai: the constant 'degree' must be an integer in 0..=20, got ${degree}`;
    }
    let p = #{};
    for k in 0..=degree {
        p[`a${k}`] = 0.0;
    }
    p
}

fn basis(y) {
    let b = [];
    let t = 1.0;
    for k in 0..=degree {
        b.push(t);
        t *= y;
    }
    b
}

fn dbasis(y) {
    let d = [0.0];
    let t = 1.0;
    for k in 1..=degree {
        d.push(k.to_float() * t);
        t *= y;
    }
    d
}
