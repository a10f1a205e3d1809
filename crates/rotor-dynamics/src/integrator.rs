//! Dormand–Prince 5(4) embedded Runge–Kutta step (FSAL) and its error norm.
//!
//! The step controller (in [`crate::Plant::advance_to`]) is the PI controller of Hairer &
//! Wanner (exponents 0.7/5 and 0.4/5, safety 0.9, growth limited to [0.2, 5], no growth
//! right after a rejection). The error norm is the maximum over the components of
//! `|err_i| / (atol_i + rtol · max(|y_i|, |y_new_i|))` with the per-component absolute
//! tolerances of [`abs_tolerances`].

use crate::model::{ContactState, Model, N, State};
use crate::model::{Discrete, ITH, ITI, ITR, IVX, IVXH, IVY, IVYH, IW, IWI, IX, IXH, IY, IYH};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: b (5th order) − b* (4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Result of one trial step.
pub(crate) struct Trial {
    pub y: State,
    /// f(t + h, y_new): the next step's first stage (FSAL).
    pub k7: State,
    /// Estimated local error vector.
    pub err: State,
    /// Contact at the new state.
    pub contact: ContactState,
}

/// One Dormand–Prince step of size `h` from `y` with `k1 = f(y)`. The right-hand side is
/// autonomous given the discrete inputs `d`. Six new evaluations, no allocation.
#[inline]
pub(crate) fn dopri_step(model: &Model, d: &Discrete, y: &State, k1: &State, h: f64) -> Trial {
    let k2 = model.rhs(&(y + k1 * (h * A21)), d);
    let k3 = model.rhs(&(y + (k1 * A31 + k2 * A32) * h), d);
    let k4 = model.rhs(&(y + (k1 * A41 + k2 * A42 + k3 * A43) * h), d);
    let k5 = model.rhs(&(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h), d);
    let k6 = model.rhs(
        &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h),
        d,
    );
    let y_new = y + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * h;
    let (k7, contact) = model.rhs_and_contact(&y_new, d);
    let err = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
    let _ = (C2, C3, C4, C5); // nodes, documented; the system is autonomous
    Trial {
        y: y_new,
        k7,
        err,
        contact,
    }
}

/// Per-component absolute tolerances derived from `abs_tol` \[m\]:
/// displacements `abs_tol`; velocities `abs_tol · ω_c` (ω_c the contact natural frequency);
/// rotor angle `abs_tol / r`; spin speeds `abs_tol · ω_c / r`; temperatures 1e-6 K per nm of
/// `abs_tol` (1e-3 K at the default).
pub(crate) fn abs_tolerances(model: &Model, abs_tol: f64) -> State {
    let wc = model.contact_frequency();
    let mut a = State::zeros();
    for i in [IX, IY, IXH, IYH] {
        a[i] = abs_tol;
    }
    for i in [IVX, IVY, IVXH, IVYH] {
        a[i] = abs_tol * wc;
    }
    a[ITH] = abs_tol / model.r;
    a[IW] = abs_tol * wc / model.r;
    a[IWI] = abs_tol * wc / model.r;
    a[ITI] = abs_tol * 1e6;
    a[ITR] = abs_tol * 1e6;
    a
}

/// Scaled maximum error norm of a trial step (≤ 1 accepts).
#[inline]
pub(crate) fn error_norm(y0: &State, t: &Trial, atol: &State, rtol: f64) -> f64 {
    let mut e = 0.0f64;
    for i in 0..N {
        let sc = atol[i] + rtol * y0[i].abs().max(t.y[i].abs());
        let q = t.err[i].abs() / sc;
        if q > e || q.is_nan() {
            e = q;
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PlantParams;

    #[test]
    fn fifth_order_on_free_flight() {
        // Free flight with unbalance is smooth: halving h reduces the error ~32×.
        let p = PlantParams {
            unbalance: 2e-5,
            ..Default::default()
        };
        let m = Model::new(&p);
        let d = Discrete {
            amb_fx: 0.0,
            amb_fy: 0.0,
            impact_velocity: 0.1,
            race_locked: false,
        };
        let mut y = State::zeros();
        y[IW] = p.initial_speed;
        y[ITI] = 293.15;
        y[ITR] = 293.15;
        let run = |h: f64, steps: usize| {
            let mut y = y;
            let mut k = m.rhs(&y, &d);
            for _ in 0..steps {
                let t = dopri_step(&m, &d, &y, &k, h);
                y = t.y;
                k = t.k7;
            }
            y
        };
        let reference = run(1e-6, 2000);
        let e1 = (run(2e-4, 10)[IX] - reference[IX]).abs();
        let e2 = (run(1e-4, 20)[IX] - reference[IX]).abs();
        let ratio = e1 / e2;
        assert!(
            ratio > 20.0 && ratio < 50.0,
            "ratio {ratio}, e1 {e1}, e2 {e2}"
        );
    }
}
