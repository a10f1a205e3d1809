//! The Dormand–Prince 5(4) stepper: an embedded explicit Runge–Kutta pair whose last stage is
//! the first stage of the next step (FSAL), with the PI step-size controller of Hairer and
//! Wanner's DOPRI5 code; `docs/model.md`, section "Integration".
//!
//! [`Stepper`] owns the integration state (time, continuous state) and everything the step
//! control remembers (proposed step, previous error, whether the last try was rejected, the
//! stages). [`Stepper::step`] tries one step towards a stop time and says what happened: the
//! step was accepted (and whether it landed on the stop time) or rejected and will be retried
//! smaller; a step the error control wants below `min_step`, a state that is not finite and a
//! mass matrix that cannot be inverted are errors. The plant ([`crate::Plant`]) calls it in a
//! loop and adds what is its own: the stop times of known events, the step limits of the
//! contact, the orbit-truth bookkeeping of every accepted step and the step budget.
//!
//! The error norm is the maximum over the components of
//! `|err_i| / (atol_i + rtol · max(|y_i|, |y_new_i|))` with the per-component absolute
//! tolerances of [`Tolerances::new`]; a step is accepted when it is at most 1.
//!
//! After an accepted step the stages `k1 … k7` of that step and the state at its start stay in
//! the stepper until the next call (the first stage of the next step is copied from `k7` only
//! then): [`Stepper::dense`] builds from them Dormand and Prince's continuous extension of the
//! step ([`DenseStep`]), a polynomial that gives the state anywhere inside the step to the
//! order of the method (Hairer, Nørsett and Wanner, *Solving Ordinary Differential Equations
//! I*, section II.6). [`Stepper::restart`] puts the stepper back at the start of such a step
//! with the step control it had there.

use serde::{Deserialize, Serialize};

use crate::model::{ContactState, Discrete, Model, N, SingularMassMatrix, SlipCoupling, State};
use crate::model::{ITH, ITI, ITR, IVX, IVXH, IVY, IVYH, IW, IWI, IX, IXH, IY, IYH};

// Butcher tableau of Dormand & Prince (1980).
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
// Continuous extension (dense output) of Dormand & Prince, as in Hairer's DOPRI5.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;
// Error coefficients: b (5th order) − b* (4th order).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// The additive Runge–Kutta pair ARK4(3)6L[2]SA of Kennedy and Carpenter (2003): an explicit
// and a singly diagonally implicit (ESDIRK, L-stable, stiffly accurate) tableau of six stages
// sharing the weights, order 4 with an embedded order 3. `X_E` is the explicit tableau,
// `X_I` the implicit one (diagonal `X_GAMMA`), `X_B` the weights and `X_D` the embedded
// weights; rows and columns are stages 1 … 6.
const X_GAMMA: f64 = 0.25;
const X_E: [[f64; 6]; 6] = [
    [0.0; 6],
    [0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [13861.0 / 62500.0, 6889.0 / 62500.0, 0.0, 0.0, 0.0, 0.0],
    [
        -116923316275.0 / 2393684061468.0,
        -2731218467317.0 / 15368042101831.0,
        9408046702089.0 / 11113171139209.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -451086348788.0 / 2902428689909.0,
        -2682348792572.0 / 7519795681897.0,
        12662868775082.0 / 11960479115383.0,
        3355817975965.0 / 11060851509271.0,
        0.0,
        0.0,
    ],
    [
        647845179188.0 / 3216320057751.0,
        73281519250.0 / 8382639484533.0,
        552539513391.0 / 3454668386233.0,
        3354512671639.0 / 8306763924573.0,
        4040.0 / 17871.0,
        0.0,
    ],
];
const X_I: [[f64; 6]; 6] = [
    [0.0; 6],
    [0.25, 0.25, 0.0, 0.0, 0.0, 0.0],
    [8611.0 / 62500.0, -1743.0 / 31250.0, 0.25, 0.0, 0.0, 0.0],
    [
        5012029.0 / 34652500.0,
        -654441.0 / 2922500.0,
        174375.0 / 388108.0,
        0.25,
        0.0,
        0.0,
    ],
    [
        15267082809.0 / 155376265600.0,
        -71443401.0 / 120774400.0,
        730878875.0 / 902184768.0,
        2285395.0 / 8070912.0,
        0.25,
        0.0,
    ],
    X_B,
];
const X_B: [f64; 6] = [
    82889.0 / 524892.0,
    0.0,
    15625.0 / 83664.0,
    69875.0 / 102672.0,
    -2260.0 / 8211.0,
    0.25,
];
const X_D: [f64; 6] = [
    4586570599.0 / 29645900160.0,
    0.0,
    178811875.0 / 945068544.0,
    814220225.0 / 1159782912.0,
    -3700637.0 / 11593932.0,
    61727.0 / 225920.0,
];

/// A step whose slip relaxation `h · rate` would be above this is taken with the Rosenbrock–W
/// additive pair (the Dormand–Prince pair is stable up to 3.3 on the negative real axis; below
/// the switch it is the more accurate of the two per evaluation).
const STIFF_SLIP: f64 = 3.3;

// Step-size control.
/// Safety factor on the step size the error estimate predicts.
const SAFETY: f64 = 0.9;
/// The local error of the embedded 4th-order solution scales as `h⁵`: the step size goes with
/// the error norm to the power `−ERROR_EXPONENT`.
const ERROR_EXPONENT: f64 = 0.2;
/// PI controller: exponent on the error norm of the previous accepted step.
const BETA: f64 = 0.04;
/// PI controller: exponent on the error norm of this step.
const ALPHA: f64 = ERROR_EXPONENT - BETA * 0.75;
/// The local error of an additive step's embedded 3rd-order solution scales as `h⁴`.
const X_ERROR_EXPONENT: f64 = 0.25;
const X_ALPHA: f64 = X_ERROR_EXPONENT - BETA * 0.75;
/// After an accepted step the next one is at most `MAX_GROWTH` times longer …
const MAX_GROWTH: f64 = 5.0;
/// … and at most `MAX_SHRINK` times shorter.
const MAX_SHRINK: f64 = 10.0;
/// After a step rejected for its error, the retry is `SAFETY · err^(−ERROR_EXPONENT)` times
/// the step, within `[REJECT_FACTOR_MIN, REJECT_FACTOR_MAX]`.
const REJECT_FACTOR_MIN: f64 = 0.1;
const REJECT_FACTOR_MAX: f64 = 0.9;
/// The retry factor when the error estimate is not finite.
const NON_FINITE_FACTOR: f64 = 0.1;
/// The error norm the controller uses at least (an exact step would ask for an infinite one).
const ERROR_FLOOR: f64 = 1e-10;
/// The remembered error norm is at least this, and starts at it.
const ERROR_MEMORY_FLOOR: f64 = 1e-4;
/// A step that would end within this relative distance of the stop time ends on it.
const LANDING_TOLERANCE: f64 = 1e-9;

/// Absolute tolerance of the two temperatures per metre of `abs_tol` \[K/m\]: 1 mK per nm,
/// 10 mK at the default 10 nm.
const TEMPERATURE_TOLERANCE_PER_METRE: f64 = 1e6;

/// Number of stages (the seventh is the first of the next step).
const STAGES: usize = 7;

/// Integrator statistics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepStats {
    /// Accepted steps since the start.
    pub accepted: u64,
    /// Rejected steps since the start.
    pub rejected: u64,
    /// Of the accepted steps, those taken with the additive (slip-implicit) pair.
    pub additive: u64,
}

/// What the error norm is measured against, and whether stiff slip may be stepped linearly
/// implicitly; fixed for a plant.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tolerances {
    /// Per-component absolute tolerances.
    atol: State,
    /// Relative tolerance.
    rtol: f64,
    /// Smallest step the error control may ask for \[s\].
    min_step: f64,
    /// Steps the slip relaxation would limit are Rosenbrock–W steps (else all are explicit).
    pub implicit_slip: bool,
}

impl Tolerances {
    /// Per-component absolute tolerances derived from `abs_tol` \[m\]: displacements
    /// `abs_tol`; velocities `abs_tol · ω_c` (ω_c the contact natural frequency); rotor angle
    /// `abs_tol / r`; spin speeds `abs_tol · ω_c / r`; temperatures
    /// `abs_tol · TEMPERATURE_TOLERANCE_PER_METRE`. `rel_tol` and `min_step` as given.
    pub fn new(model: &Model, abs_tol: f64, rel_tol: f64, min_step: f64) -> Tolerances {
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
        a[ITI] = abs_tol * TEMPERATURE_TOLERANCE_PER_METRE;
        a[ITR] = abs_tol * TEMPERATURE_TOLERANCE_PER_METRE;
        Tolerances {
            atol: a,
            rtol: rel_tol,
            min_step,
            implicit_slip: true,
        }
    }

    /// Scaled maximum error norm of a step from `y0` to `y1` with error estimate `err`
    /// (≤ 1 accepts; NaN when the estimate is NaN), and the component it is taken from (the
    /// first NaN one, or 0 when every component is exact).
    #[inline]
    fn error_norm(&self, y0: &State, y1: &State, err: &State) -> (f64, usize) {
        let (mut e, mut at) = (0.0f64, 0);
        for i in 0..N {
            let sc = self.atol[i] + self.rtol * y0[i].abs().max(y1[i].abs());
            let q = err[i].abs() / sc;
            if (q > e || q.is_nan()) && !e.is_nan() {
                (e, at) = (q, i);
            }
        }
        (e, at)
    }
}

/// Where `f(t, y)` at the current state is.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
enum Fsal {
    /// Nowhere: the state or the inputs changed since it was evaluated.
    #[default]
    Stale,
    /// In the first stage (after a rejected try).
    First,
    /// In the last stage of the accepted step that ended here.
    Last,
}

/// The method of a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) enum Method {
    /// The explicit Dormand–Prince 5(4) pair.
    #[default]
    DormandPrince,
    /// The additive pair ARK4(3)6L[2]SA: implicit in the slip's rank-one linearisation,
    /// explicit in the rest.
    Additive,
}

impl Method {
    /// The exponents of the step-size proposal: on the error norm after an accepted step
    /// (PI controller), and after a rejected one.
    fn exponents(self) -> (f64, f64) {
        match self {
            Method::DormandPrince => (ALPHA, ERROR_EXPONENT),
            Method::Additive => (X_ALPHA, X_ERROR_EXPONENT),
        }
    }
}

/// What one call of [`Stepper::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Step {
    /// The step was accepted: the state is now at `t0 + h`.
    Accepted(AcceptedStep),
    /// The step was rejected; the next call retries with a shorter one.
    Rejected(Rejection),
}

/// An accepted step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AcceptedStep {
    /// Where it started \[s\].
    pub t0: f64,
    /// Its length \[s\].
    pub h: f64,
    /// It ended exactly on the stop time.
    pub landed: bool,
    /// Its method.
    pub method: Method,
    /// The contact at its end.
    pub end: ContactState,
    /// The step control at its start (what [`Stepper::restart`] goes back to).
    pub control: Control,
}

/// What the step-size control remembers between steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Control {
    /// Proposed next step \[s\].
    pub h: f64,
    /// Error norm of the last accepted step (PI controller memory).
    pub err_old: f64,
}

impl Control {
    /// Checks a decoded step control: the name, value and expectation of the first part that
    /// no stepper reaches.
    pub fn check(&self) -> Result<(), (&'static str, f64, String)> {
        if !(self.h.is_finite() && self.h > 0.0) {
            return Err(("proposed step", self.h, "a finite step > 0 s".into()));
        }
        if !(self.err_old.is_finite() && self.err_old >= ERROR_MEMORY_FLOOR) {
            return Err((
                "previous error norm",
                self.err_old,
                format!("a finite value >= {ERROR_MEMORY_FLOOR:e}"),
            ));
        }
        Ok(())
    }
}

/// Dormand and Prince's continuous extension of one accepted step: the state anywhere in
/// `[t0, t0 + h]` from five coefficient vectors, `y(t0 + θh) = r0 + θ(r1 + (1−θ)(r2 +
/// θ(r3 + (1−θ) r4)))`, exact at both ends (to rounding at the far one) and accurate to fourth
/// order inside.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct DenseStep {
    /// Start of the step \[s\].
    pub t0: f64,
    /// Its length \[s\].
    pub h: f64,
    /// The coefficients; `r[0]` is the state at `t0`.
    pub r: [State; 5],
}

impl DenseStep {
    /// The state at `t` (meant for `t0 ≤ t ≤ t0 + h`). No allocation.
    #[inline]
    pub fn at(&self, t: f64) -> State {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        r[0] + (r[1] + (r[2] + (r[3] + r[4] * s1) * s) * s1) * s
    }

    /// The state at the start of the step.
    pub fn start(&self) -> &State {
        &self.r[0]
    }

    /// Checks a decoded step: finite start, a finite length > 0 and finite coefficients.
    pub fn check(&self) -> Result<(), (&'static str, f64, String)> {
        if !(self.t0.is_finite() && self.t0 >= 0.0) {
            return Err(("pending step start", self.t0, "a finite time >= 0 s".into()));
        }
        if !(self.h.is_finite() && self.h > 0.0) {
            return Err(("pending step length", self.h, "a finite step > 0 s".into()));
        }
        for r in &self.r {
            if let Some((_, v)) = first_non_finite(r) {
                return Err(("pending step coefficient", v, "a finite value".into()));
            }
        }
        Ok(())
    }
}

/// Why a step was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rejection {
    /// Its error norm was above 1.
    Error,
    /// Its error estimate was not finite.
    NonFiniteError,
    /// The caller's limit refused it (a step across a change of contact state too long).
    Limit,
}

/// Why the stepper cannot go on. The state stays where it was before the failing call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StepError {
    /// After a rejection the error control needs a step `h` below `min_step`.
    StepSizeUnderflow { h: f64 },
    /// A rejected try's state was not finite and no shorter step is allowed: component
    /// `index` was `value`.
    NonFiniteState { index: usize, value: f64 },
    /// The right-hand side could not be evaluated.
    SingularMassMatrix(SingularMassMatrix),
}

impl From<SingularMassMatrix> for StepError {
    fn from(e: SingularMassMatrix) -> StepError {
        StepError::SingularMassMatrix(e)
    }
}

/// The integration state and the step-size control. Serialised: time, state, proposed step,
/// remembered error and the statistics. The stages are not: the first stage of the next step,
/// a function of the state and the inputs, is evaluated again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Stepper {
    t: f64,
    y: State,
    /// Proposed next step \[s\].
    h: f64,
    /// Error norm of the last accepted step (PI controller memory).
    err_old: f64,
    stats: StepStats,
    /// Stages `k1 … k7` of the last step tried: the derivatives of a Dormand–Prince step; for
    /// an additive step the derivatives at its six stages (the first at its start) in
    /// `k1 … k6` and the derivative at its end in `k7`.
    #[serde(skip, default = "no_stages")]
    k: [State; STAGES],
    /// The contact at the current state, once the first stage is at hand (not `Fsal::Stale`).
    #[serde(skip)]
    contact: ContactState,
    /// The method of the last step tried.
    #[serde(skip)]
    method: Method,
    /// The end of the last step tried.
    #[serde(skip)]
    y_trial: State,
    /// The start of the last step accepted.
    #[serde(skip)]
    y_start: State,
    /// Where the first stage of the next step is.
    #[serde(skip)]
    fsal: Fsal,
    /// The last try was rejected: the next accepted step may not grow.
    #[serde(skip)]
    rejected_last: bool,
    /// The component with the largest scaled error in the last step tried (a diagnostic of
    /// what limits the step; not saved, 0 after a restore).
    #[serde(skip)]
    limiting: usize,
}

fn no_stages() -> [State; STAGES] {
    [State::zeros(); STAGES]
}

impl Stepper {
    /// A stepper at `t = 0` in state `y` that tries `h` first.
    pub fn new(y: State, h: f64) -> Stepper {
        Stepper {
            t: 0.0,
            y,
            h,
            err_old: ERROR_MEMORY_FLOOR,
            stats: StepStats::default(),
            k: no_stages(),
            contact: ContactState::default(),
            method: Method::DormandPrince,
            y_trial: State::zeros(),
            y_start: State::zeros(),
            fsal: Fsal::Stale,
            rejected_last: false,
            limiting: 0,
        }
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn state(&self) -> &State {
        &self.y
    }

    /// Proposed next step \[s\].
    pub fn proposed_step(&self) -> f64 {
        self.h
    }

    /// The state component whose scaled error was the largest in the last step tried.
    pub fn limiting_component(&self) -> usize {
        self.limiting
    }

    /// Checks the step control of a decoded stepper: the name, value and expectation of the
    /// first part that no stepper reaches.
    pub fn check(&self) -> Result<(), (&'static str, f64, String)> {
        self.control().check()
    }

    /// The step control now.
    fn control(&self) -> Control {
        Control {
            h: self.h,
            err_old: self.err_old,
        }
    }

    /// The continuous extension of the step `a` just accepted (valid until the next call of
    /// [`Stepper::step`]). Five vector combinations, no evaluation of the right-hand side.
    /// An additive step's extension is the cubic Hermite interpolant of its two ends (the same
    /// form with `r4 = 0`), accurate to third order inside like the Dormand–Prince one.
    pub fn dense(&self, a: &AcceptedStep) -> DenseStep {
        let k = &self.k;
        let h = a.h;
        let y0 = self.y_start;
        let dy = self.y - y0;
        let r2 = k[0] * h - dy;
        let r3 = dy - k[STAGES - 1] * h - r2;
        let r4 = match a.method {
            Method::DormandPrince => {
                (k[0] * D1 + k[2] * D3 + k[3] * D4 + k[4] * D5 + k[5] * D6 + k[6] * D7) * h
            }
            Method::Additive => State::zeros(),
        };
        DenseStep {
            t0: a.t0,
            h,
            r: [y0, dy, r2, r3, r4],
        }
    }

    /// Puts the stepper back at time `t` in state `y` with the step control `control` (the
    /// start of an accepted step and the control it had there); the statistics carry on.
    pub fn restart(&mut self, t: f64, y: State, control: Control) {
        self.t = t;
        self.y = y;
        self.h = control.h;
        self.err_old = control.err_old;
        self.fsal = Fsal::Stale;
        self.rejected_last = false;
    }

    /// Accepted and rejected steps so far.
    pub fn stats(&self) -> StepStats {
        self.stats
    }

    /// Sets state component `i` (a discrete change, such as the race locking).
    pub fn set_component(&mut self, i: usize, value: f64) {
        self.y[i] = value;
        self.fsal = Fsal::Stale;
    }

    /// The right-hand side changed at the current state (an input changed).
    pub fn rhs_changed(&mut self) {
        self.fsal = Fsal::Stale;
    }

    /// Starts a new run of steps: a rejection at the end of an earlier (failed) run does not
    /// hold back the first accepted step.
    pub fn start_run(&mut self) {
        self.rejected_last = false;
    }

    /// Tries one step from the current state towards `t_stop`, at most `h_max` long. A step
    /// the error control accepts is still rejected when `limit(h, &contact_at_its_end)` gives
    /// a retry step.
    #[inline]
    pub fn step(
        &mut self,
        model: &Model,
        d: &Discrete,
        tol: &Tolerances,
        t_stop: f64,
        h_max: f64,
        limit: impl FnOnce(f64, &ContactState) -> Option<f64>,
    ) -> Result<Step, StepError> {
        match self.fsal {
            Fsal::Stale => {
                self.contact = model.rhs_and_contact_into(&self.y, d, &mut self.k[0])?;
            }
            Fsal::Last => self.k[0] = self.k[STAGES - 1],
            Fsal::First => {}
        }
        self.fsal = Fsal::First;
        let mut h = self.h.min(h_max);
        let remaining = t_stop - self.t;
        let landed = h >= remaining * (1.0 - LANDING_TOLERANCE) || self.t + h >= t_stop;
        if landed {
            h = remaining;
        }
        let stiff = if tol.implicit_slip {
            model
                .slip_coupling(&self.y, d, &self.contact, STIFF_SLIP / h)
                .filter(|c| h * c.rate() > STIFF_SLIP)
        } else {
            None
        };
        let (end, error) = match stiff {
            None => {
                self.method = Method::DormandPrince;
                (self.stages(model, d, h)?, self.error_estimate(h))
            }
            Some(coupling) => {
                self.method = Method::Additive;
                self.additive_stages(model, d, h, &coupling)?
            }
        };
        let (mut err, limiting) = tol.error_norm(&self.y, &self.y_trial, &error);
        self.limiting = limiting;
        if !err.is_finite() {
            err = f64::INFINITY;
        }
        let (retry, why) = if err <= 1.0 {
            match limit(h, &end) {
                None => {
                    let (t0, control, method) = (self.t, self.control(), self.method);
                    self.accept(h, err, landed.then_some(t_stop), &end);
                    return Ok(Step::Accepted(AcceptedStep {
                        t0,
                        h,
                        landed,
                        method,
                        end,
                        control,
                    }));
                }
                Some(retry) => (retry, Rejection::Limit),
            }
        } else if err.is_finite() {
            let exponent = self.method.exponents().1;
            let factor = (SAFETY * err.powf(-exponent)).clamp(REJECT_FACTOR_MIN, REJECT_FACTOR_MAX);
            (h * factor, Rejection::Error)
        } else {
            (h * NON_FINITE_FACTOR, Rejection::NonFiniteError)
        };
        self.stats.rejected += 1;
        if retry < tol.min_step {
            if why == Rejection::NonFiniteError
                && let Some((index, value)) = first_non_finite(&self.y_trial)
            {
                return Err(StepError::NonFiniteState { index, value });
            }
            return Err(StepError::StepSizeUnderflow { h: retry });
        }
        self.h = retry;
        self.rejected_last = true;
        Ok(Step::Rejected(why))
    }

    /// The stages `k2 … k7` of a step of length `h` (into `self.k`, `k1` at hand) and its end
    /// (into `self.y_trial`); gives the contact there. Six evaluations, no allocation.
    #[inline]
    fn stages(
        &mut self,
        model: &Model,
        d: &Discrete,
        h: f64,
    ) -> Result<ContactState, SingularMassMatrix> {
        let y = &self.y;
        let k = &mut self.k;
        let at = y + k[0] * (h * A21);
        model.rhs_into(&at, d, &mut k[1])?;
        let at = y + (k[0] * A31 + k[1] * A32) * h;
        model.rhs_into(&at, d, &mut k[2])?;
        let at = y + (k[0] * A41 + k[1] * A42 + k[2] * A43) * h;
        model.rhs_into(&at, d, &mut k[3])?;
        let at = y + (k[0] * A51 + k[1] * A52 + k[2] * A53 + k[3] * A54) * h;
        model.rhs_into(&at, d, &mut k[4])?;
        let at = y + (k[0] * A61 + k[1] * A62 + k[2] * A63 + k[3] * A64 + k[4] * A65) * h;
        model.rhs_into(&at, d, &mut k[5])?;
        self.y_trial = y + (k[0] * B1 + k[2] * B3 + k[3] * B4 + k[4] * B5 + k[5] * B6) * h;
        let _ = (C2, C3, C4, C5); // nodes, documented; the system is autonomous
        model.rhs_and_contact_into(&self.y_trial, d, &mut k[6])
    }

    /// The stages of an additive step of length `h` (their derivatives into `k2 … k6`, `k1` at
    /// hand), its end (into `self.y_trial`) with the derivative there (into `k7`), and its
    /// error estimate; gives the contact at its end. The right-hand side is split at the
    /// step's start `y0` into `f_I(y) = J_s (y − y0)`, the slip's rank-one linearisation
    /// `J_s = k_f b gᵀ`, taken implicitly, and `f_E = f − f_I`, taken explicitly. A stage
    /// `Y_i = y0 + Z_i` solves `(I − hγ J_s) Z_i = R_i`, by Sherman–Morrison in closed form:
    /// `Z_i = R_i + b · hγ k_f (gᵀR_i) / (1 − hγ k_f gᵀb)`. As `f_E + f_I = f`, the step is
    /// `y0 + h Σ b_j f(Y_j)`. Six evaluations, no allocation.
    #[inline]
    fn additive_stages(
        &mut self,
        model: &Model,
        d: &Discrete,
        h: f64,
        s: &SlipCoupling,
    ) -> Result<(ContactState, State), SingularMassMatrix> {
        let hkf = h * s.kf;
        // gᵀZ_i = gᵀR_i / (1 − hγ k_f gᵀb); gᵀb < 0, so the divisor is above 1.
        let divisor = 1.0 - X_GAMMA * hkf * s.gb;
        let y = self.y;
        // σ_j = gᵀZ_j: the implicit part of stage j is f_I(Y_j) = k_f b σ_j.
        let mut sigma = [0.0f64; 6];
        for i in 1..6 {
            let mut r = State::zeros();
            let mut implicit = 0.0;
            for j in 0..i {
                r += self.k[j] * (h * X_E[i][j]);
                implicit += (X_I[i][j] - X_E[i][j]) * sigma[j];
            }
            r += s.b * (hkf * implicit);
            let gr = s.g.dot(&r);
            sigma[i] = gr / divisor;
            let z = r + s.b * (X_GAMMA * hkf * sigma[i]);
            model.rhs_into(&(y + z), d, &mut self.k[i])?;
        }
        let k = &self.k;
        let mut step = State::zeros();
        let mut error = State::zeros();
        for j in 0..6 {
            step += k[j] * (h * X_B[j]);
            error += k[j] * (h * (X_B[j] - X_D[j]));
        }
        self.y_trial = y + step;
        // The estimate's component along the slip mode is what the mode's own relaxation
        // removes within the step: filtered by (I − hγ J_s)⁻¹ as for stiff implicit methods.
        let ge = s.g.dot(&error) / divisor;
        error += s.b * (X_GAMMA * hkf * ge);
        let end = model.rhs_and_contact_into(&self.y_trial, d, &mut self.k[STAGES - 1])?;
        Ok((end, error))
    }

    /// Estimated local error of the step of length `h` whose stages are in `self.k`.
    #[inline]
    fn error_estimate(&self, h: f64) -> State {
        let k = &self.k;
        (k[0] * E1 + k[2] * E3 + k[3] * E4 + k[4] * E5 + k[5] * E6 + k[6] * E7) * h
    }

    /// Takes the step tried (ending on `landing` when given, on contact `end`) and chooses the
    /// next step.
    fn accept(&mut self, h: f64, err: f64, landing: Option<f64>, end: &ContactState) {
        self.t = landing.unwrap_or(self.t + h);
        self.y_start = self.y;
        self.y = self.y_trial;
        self.contact = *end;
        self.stats.accepted += 1;
        self.stats.additive += u64::from(self.method == Method::Additive);
        let alpha = self.method.exponents().0;
        let fac = (err.max(ERROR_FLOOR).powf(alpha) / self.err_old.powf(BETA) / SAFETY)
            .clamp(1.0 / MAX_GROWTH, MAX_SHRINK);
        let mut h_new = h / fac;
        if self.rejected_last {
            h_new = h_new.min(h);
        }
        self.err_old = err.max(ERROR_MEMORY_FLOOR);
        // A step clipped to land on the stop time keeps the step the controller had before.
        self.h = if landing.is_some() {
            h_new.max(self.h)
        } else {
            h_new
        };
        self.rejected_last = false;
        self.fsal = Fsal::Last;
    }
}

/// The first component of `y` that is not finite, with its value.
pub(crate) fn first_non_finite(y: &State) -> Option<(usize, f64)> {
    y.iter().copied().enumerate().find(|(_, v)| !v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PlantParams;

    /// Free flight with unbalance from the centre (smooth): model, inputs, start state.
    fn free_flight() -> (Model, Discrete, State) {
        let p = PlantParams {
            unbalance: 2e-5,
            ..Default::default()
        };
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
        (Model::new(&p), d, y)
    }

    /// `steps` fixed steps of `h` from `y`, no error control.
    fn fixed_steps(m: &Model, d: &Discrete, y: State, h: f64, steps: usize) -> State {
        let mut s = Stepper::new(y, h);
        s.k[0] = m.rhs(&y, d).unwrap();
        for _ in 0..steps {
            s.stages(m, d, h).unwrap();
            s.y = s.y_trial;
            s.k[0] = s.k[STAGES - 1];
        }
        s.y
    }

    #[test]
    fn fifth_order_on_free_flight() {
        // Free flight with unbalance is smooth: halving h reduces the error ~32×.
        let (m, d, y) = free_flight();
        let run = |h: f64, steps: usize| fixed_steps(&m, &d, y, h, steps);
        let reference = run(1e-6, 2000);
        let e1 = (run(2e-4, 10)[IX] - reference[IX]).abs();
        let e2 = (run(1e-4, 20)[IX] - reference[IX]).abs();
        let ratio = e1 / e2;
        assert!(
            ratio > 20.0 && ratio < 50.0,
            "ratio {ratio}, e1 {e1}, e2 {e2}"
        );
    }

    #[test]
    fn the_continuous_extension_meets_the_step_ends_and_is_fourth_order_inside() {
        // Free flight with unbalance, one step of h from the same state: the extension starts
        // on the start state, ends on the new state to rounding, and its error at mid-step
        // against a fine reference falls at least 20 times when h is halved (a local error of
        // h^5 or better; 62 times is measured, the mid-step being a point of higher order).
        let (m, d, y) = free_flight();
        let tol = Tolerances::new(&m, 1.0, 1.0, 1e-12);
        let fine = |t: f64| fixed_steps(&m, &d, y, t / 4000.0, 4000);
        let mid_error = |h: f64| {
            let mut s = Stepper::new(y, h);
            let Ok(Step::Accepted(a)) = s.step(&m, &d, &tol, 1.0, h, |_, _| None) else {
                panic!("accepted");
            };
            let dense = s.dense(&a);
            assert_eq!(dense.at(0.0), y);
            let end = dense.at(h);
            for i in 0..N {
                assert!(
                    (end[i] - s.y[i]).abs() <= 1e-12 * s.y[i].abs().max(1e-12),
                    "{i}"
                );
            }
            (dense.at(0.5 * h)[IX] - fine(0.5 * h)[IX]).abs()
        };
        let (e1, e2) = (mid_error(4e-4), mid_error(2e-4));
        let ratio = e1 / e2;
        assert!(
            ratio > 20.0 && ratio < 100.0,
            "ratio {ratio}, e1 {e1}, e2 {e2}"
        );
    }

    /// The reference machine dropped from the centre, its model, inputs and tolerances.
    fn drop() -> (Model, Discrete, Tolerances, State) {
        let p = PlantParams::default();
        let m = Model::new(&p);
        let d = Discrete {
            amb_fx: 0.0,
            amb_fy: 0.0,
            impact_velocity: p.min_impact_velocity,
            race_locked: false,
        };
        let tol = Tolerances::new(&m, p.abs_tol, p.rel_tol, p.min_step);
        let mut y = State::zeros();
        y[IW] = p.initial_speed;
        y[ITI] = p.initial_race_temperature;
        y[ITR] = p.initial_rotor_temperature;
        (m, d, tol, y)
    }

    #[test]
    fn an_accepted_step_keeps_its_stages_until_the_next() {
        let (m, d, tol, y0) = drop();
        let mut s = Stepper::new(y0, 1e-5);
        let Ok(Step::Accepted(a)) = s.step(&m, &d, &tol, 1.0, 1e-3, |_, _| None) else {
            panic!("the first step is accepted");
        };
        assert_eq!((a.t0, a.h, a.landed), (0.0, 1e-5, false));
        assert_eq!(s.time(), 1e-5);
        assert_eq!(a.end, m.contact(s.state(), &d));
        // What a continuous extension needs: k1 at the start, k7 at the end, and the stages
        // that make up the new state.
        let k = &s.k;
        assert_eq!(k[0], m.rhs(&y0, &d).unwrap());
        assert_eq!(k[STAGES - 1], m.rhs(s.state(), &d).unwrap());
        let y1 = y0 + (k[0] * B1 + k[2] * B3 + k[3] * B4 + k[4] * B5 + k[5] * B6) * a.h;
        assert_eq!(*s.state(), y1);
        // The next step starts from k7 (first same as last).
        let k7 = k[STAGES - 1];
        s.step(&m, &d, &tol, 1.0, 1e-3, |_, _| None).unwrap();
        assert_eq!(s.k[0], k7);
    }

    #[test]
    fn a_step_lands_on_the_stop_time_and_a_refused_one_is_retried_shorter() {
        let (m, d, tol, y0) = drop();
        let mut s = Stepper::new(y0, 1e-5);
        // A stop within the proposed step: the step ends exactly on it and the proposal is
        // kept for the next step.
        let Ok(Step::Accepted(a)) = s.step(&m, &d, &tol, 3e-6, 1e-3, |_, _| None) else {
            panic!("accepted");
        };
        assert!(a.landed);
        assert_eq!(s.time(), 3e-6);
        assert!(s.proposed_step() >= 1e-5);
        // The caller refuses: rejected, nothing moves, the retry is the one asked for.
        let before = s.clone();
        let r = s.step(&m, &d, &tol, 1.0, 1e-3, |h, _| Some(0.25 * h));
        assert_eq!(r, Ok(Step::Rejected(Rejection::Limit)));
        assert_eq!((s.time(), s.state()), (before.time(), before.state()));
        let retry = s.proposed_step();
        assert_eq!(retry, 0.25 * before.proposed_step());
        assert_eq!(s.stats().rejected, 1);
        // After a rejection the next accepted step does not grow the step.
        let Ok(Step::Accepted(b)) = s.step(&m, &d, &tol, 1.0, 1e-3, |_, _| None) else {
            panic!("accepted");
        };
        assert_eq!(b.h, retry);
        assert!(s.proposed_step() <= retry);
    }

    #[test]
    fn the_error_norm_says_which_component_it_comes_from() {
        let (_, _, tol, y0) = drop();
        let mut err = State::zeros();
        assert_eq!(tol.error_norm(&y0, &y0, &err), (0.0, 0));
        err[IWI] = 10.0 * tol.atol[IWI];
        err[IX] = 2.0 * tol.atol[IX];
        assert_eq!(tol.error_norm(&y0, &y0, &err), (10.0, IWI));
        err[IVYH] = f64::NAN;
        let (e, at) = tol.error_norm(&y0, &y0, &err);
        assert!(e.is_nan());
        assert_eq!(at, IVYH);
    }

    #[test]
    fn a_retry_below_min_step_is_an_error() {
        let (m, d, mut tol, y0) = drop();
        tol.min_step = 1e-6;
        let mut s = Stepper::new(y0, 1e-5);
        let e = s.step(&m, &d, &tol, 1.0, 1e-3, |h, _| Some(0.05 * h));
        assert_eq!(e, Err(StepError::StepSizeUnderflow { h: 0.05 * 1e-5 }));
        assert_eq!(s.time(), 0.0);
    }

    #[test]
    fn the_additive_tableaus_meet_the_order_conditions() {
        // Shared nodes and weights: every order-4 condition of an additive pair with the two
        // matrices in every position, and the order-3 conditions of the embedded weights. A
        // mistyped coefficient fails one of them by far more than rounding.
        let c: Vec<f64> = (0..6).map(|i| X_E[i].iter().sum()).collect();
        for i in 0..6 {
            let ci: f64 = X_I[i].iter().sum();
            assert!((ci - c[i]).abs() < 1e-14, "row {i}: {ci} vs {}", c[i]);
        }
        let dot = |w: &[f64; 6], v: &[f64]| -> f64 { (0..6).map(|i| w[i] * v[i]).sum() };
        let times = |a: &[[f64; 6]; 6], v: &[f64]| -> Vec<f64> {
            (0..6)
                .map(|i| (0..6).map(|j| a[i][j] * v[j]).sum())
                .collect()
        };
        let pow = |k: i32| -> Vec<f64> { c.iter().map(|x| x.powi(k)).collect() };
        let close = |got: f64, want: f64, what: &str| {
            assert!((got - want).abs() < 1e-12, "{what}: {got} vs {want}");
        };
        for (w, order, name) in [(&X_B, 4, "b"), (&X_D, 3, "d")] {
            close(w.iter().sum(), 1.0, name);
            close(dot(w, &c), 0.5, name);
            close(dot(w, &pow(2)), 1.0 / 3.0, name);
            for a in [&X_E, &X_I] {
                close(dot(w, &times(a, &c)), 1.0 / 6.0, name);
            }
            if order == 4 {
                close(dot(w, &pow(3)), 0.25, name);
                for a in [&X_E, &X_I] {
                    let ac = times(a, &c);
                    let cac: Vec<f64> = (0..6).map(|i| c[i] * ac[i]).collect();
                    close(dot(w, &cac), 1.0 / 8.0, name);
                    close(dot(w, &times(a, &pow(2))), 1.0 / 12.0, name);
                    for a2 in [&X_E, &X_I] {
                        close(dot(w, &times(a, &times(a2, &c))), 1.0 / 24.0, name);
                    }
                }
            }
        }
        // The implicit part is stiffly accurate: its last row is the weights.
        assert_eq!(X_I[5], X_B);
    }

    /// The reference machine at rest at the bottom of the bore under a load `load` \[N\]
    /// (AMB force down plus the weight) on a rigid support, the journal rolling on the race at
    /// `spin` \[rad/s\]: model, inputs and state, in a permanent contact.
    fn rolling(load: f64, spin: f64, friction: f64) -> (Model, Discrete, State) {
        let p = PlantParams {
            friction_coefficient: friction,
            unbalance: 1e-6,
            rigid_support: true,
            ..Default::default()
        };
        let m = Model::new(&p);
        let d = Discrete {
            amb_fx: 0.0,
            amb_fy: -(load - p.rotor_mass * p.gravity),
            impact_velocity: p.min_impact_velocity,
            race_locked: false,
        };
        let c = p.clearance;
        let mut y = State::zeros();
        y[IY] = -(c + (load / p.contact_stiffness).powf(1.0 / p.contact_exponent));
        y[IW] = spin;
        // Rolling with a small slip, 0.2 v0.
        y[IWI] = (spin * p.journal_radius - 0.2 * p.friction_regularization_velocity)
            / (p.journal_radius + c);
        y[ITI] = p.ambient_temperature;
        y[ITR] = p.ambient_temperature;
        (m, d, y)
    }

    /// `steps` additive steps of `h` from `y` (each linearised at its own start).
    fn additive_steps(m: &Model, d: &Discrete, y: State, h: f64, steps: usize) -> State {
        let mut s = Stepper::new(y, h);
        for _ in 0..steps {
            let cs = m.rhs_and_contact_into(&s.y, d, &mut s.k[0]).unwrap();
            let coupling = m
                .slip_coupling(&s.y, d, &cs, 0.0)
                .expect("in rolling contact");
            s.additive_stages(m, d, h, &coupling).unwrap();
            s.y = s.y_trial;
        }
        s.y
    }

    #[test]
    fn the_additive_pair_is_fourth_order_where_the_slip_is_not_stiff() {
        // A light load and friction: the slip relaxes slowly, every method is accurate, and
        // the additive steps converge to the explicit reference at order 4 (halving the step
        // divides the error over a fixed time by about 16).
        let (m, d, y) = rolling(100.0, 1000.0, 0.01);
        let t = 4e-4;
        let reference = fixed_steps(&m, &d, y, t / 4000.0, 4000);
        let error = |n: usize| {
            let e = additive_steps(&m, &d, y, t / n as f64, n) - reference;
            e[IVY].abs() / 1e-3 + e[IWI].abs()
        };
        let (e1, e2) = (error(4), error(8));
        let ratio = e1 / e2;
        assert!(
            ratio > 10.0 && ratio < 40.0,
            "ratio {ratio}, e1 {e1}, e2 {e2}"
        );
    }

    #[test]
    fn an_additive_step_far_beyond_the_explicit_limit_relaxes_the_slip() {
        // A heavy load and high friction: the slip relaxes at millions per second. Steps of a
        // thousand relaxation times leave it near its rolling value; the explicit pair at the
        // same steps throws it out of the rolling band into a spurious sliding (the saturating
        // friction keeps it from growing further).
        let (m, d, y) = rolling(5000.0, 1250.0, 0.8);
        let slip = |y: &State| m.contact(y, &d).slip_velocity;
        let cs = m.contact(&y, &d);
        let rate = m.slip_coupling(&y, &d, &cs, 0.0).unwrap().rate();
        let h = 1000.0 / rate;
        assert!(rate > 1e6 && h < 1e-3, "rate {rate} 1/s");
        let implicit = additive_steps(&m, &d, y, h, 5);
        let v0 = PlantParams::default().friction_regularization_velocity;
        assert!(
            slip(&implicit).abs() < 0.2 * v0,
            "slip {} m/s",
            slip(&implicit)
        );
        let explicit = fixed_steps(&m, &d, y, h, 5);
        assert!(
            slip(&explicit).abs() >= 5.0 * v0,
            "explicit slip {} m/s",
            slip(&explicit)
        );
    }
}
