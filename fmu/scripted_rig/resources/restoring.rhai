// Restoring law of the scripted rig: m y'' + c y' + k (y + g(y)) = k x.
// g(y) is in displacement units; the FMU parameters p1..p4 are visible here as constants.
// Shipped law: the cubic polynomial of the paper's eq. (19), g(y) = p1 + p2 y + p3 y^2 + p4 y^3.
// All parameters default to 0 (the linear rig); p4 = k' gives the Duffing rig of eq. (9).
fn g(y) {
    p1 + y * (p2 + y * (p3 + y * p4))
}
