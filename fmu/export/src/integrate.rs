//! The fixed-step integrator every rig plant uses: classic fourth-order Runge–Kutta over
//! `substeps` equal sub-steps of one communication step. Inputs are linear over the step, so the
//! derivative function receives the time `tau` into the step and evaluates them itself.

use std::convert::Infallible;

/// The largest substep count a plant accepts: beyond it a step would take seconds.
pub const MAX_SUBSTEPS: i32 = 100_000;

/// The integer `substeps` parameter every plant declares, checked (1..=MAX_SUBSTEPS).
pub fn substeps(io: &crate::Io, var: crate::Var) -> Result<u32, String> {
    let n = io.get_integer(var);
    if (1..=MAX_SUBSTEPS).contains(&n) {
        Ok(n as u32)
    } else {
        Err(format!("parameter {} must be in 1..={MAX_SUBSTEPS}, got {n}", var.name))
    }
}

/// Checks a plant's state after a step: a diverged integration is an error naming the state
/// variables (`names`, in the order of `state`) rather than NaN outputs.
#[inline]
pub fn finite_state(names: &str, state: &[f64]) -> Result<(), String> {
    if state.iter().all(|x| x.is_finite()) { Ok(()) } else { Err(non_finite(names, state)) }
}

#[cold]
#[inline(never)]
fn non_finite(names: &str, state: &[f64]) -> String {
    format!("state became non-finite ({names} = {state:?})")
}

/// Advances `state` by `h` in `substeps` RK4 steps; `f(tau, x)` is dx/dt at `tau` into the step.
pub fn rk4<const N: usize>(state: &mut [f64; N], h: f64, substeps: u32, mut f: impl FnMut(f64, &[f64; N]) -> [f64; N]) {
    let _ = try_rk4::<N, Infallible>(state, h, substeps, |t, x| Ok(f(t, x)));
}

/// [`rk4`] for a derivative that can fail (a scripted law); the state is left unchanged on error.
pub fn try_rk4<const N: usize, E>(
    state: &mut [f64; N],
    h: f64,
    substeps: u32,
    mut f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
) -> Result<(), E> {
    let n = substeps.max(1);
    let dt = h / n as f64;
    let mut s = *state;
    let axpy = |x: &[f64; N], a: f64, k: &[f64; N]| -> [f64; N] { std::array::from_fn(|j| x[j] + a * k[j]) };
    for i in 0..n {
        let tau = i as f64 * dt;
        let k1 = f(tau, &s)?;
        let k2 = f(tau + 0.5 * dt, &axpy(&s, 0.5 * dt, &k1))?;
        let k3 = f(tau + 0.5 * dt, &axpy(&s, 0.5 * dt, &k2))?;
        let k4 = f(tau + dt, &axpy(&s, dt, &k3))?;
        for j in 0..N {
            s[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    *state = s;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_an_oscillator_to_fourth_order() {
        // x'' = -x from (1, 0): exact solution cos t.
        let err = |substeps| {
            let mut s = [1.0, 0.0];
            for _ in 0..10 {
                rk4(&mut s, 0.1, substeps, |_, x| [x[1], -x[0]]);
            }
            (s[0] - 1.0f64.cos()).abs()
        };
        let (e1, e2) = (err(1), err(2));
        assert!(e1 < 1e-6);
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.2, "observed order {order}");
    }

    #[test]
    fn finite_state_names_the_variables() {
        assert_eq!(finite_state("y, v", &[1.0, -2.0]), Ok(()));
        assert_eq!(finite_state("y, v", &[1.0, f64::NAN]).unwrap_err(), "state became non-finite (y, v = [1.0, NaN])");
        assert!(finite_state("y", &[f64::INFINITY]).is_err());
    }

    #[test]
    fn time_argument_follows_the_substeps_and_errors_leave_the_state() {
        // x' = tau integrates to h²/2 exactly (RK4 is exact for polynomials of degree ≤ 3 in t).
        let mut s = [0.0];
        rk4(&mut s, 0.5, 3, |t, _| [t]);
        assert!((s[0] - 0.125).abs() < 1e-15);
        let mut s = [1.0];
        let r = try_rk4(&mut s, 0.5, 4, |t, x| if t > 0.2 { Err("boom") } else { Ok([x[0]]) });
        assert_eq!(r, Err("boom"));
        assert_eq!(s, [1.0]);
    }
}
