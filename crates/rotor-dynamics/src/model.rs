//! The right-hand side of the rotor–TDB equations: rotor (3 DOF), TDB housing on its
//! support (2 DOF), inner race spin (1 DOF) and the two thermal nodes. `docs/model.md`,
//! section "The plant" (subsections "Rotor", "Contact", "Friction", "Inner race", "Support"
//! and "Thermal"), derives them.
//!
//! # Equations
//!
//! Generalised coordinates of the rotor: the geometric (journal) centre `(x, y)` relative to
//! the nominal TDB centre and the rotor angle `θ`. The centre of mass sits at
//! `(x + e cos θ, y + e sin θ)`. From `T = ½ m |v_cm|² + ½ J_c θ̇²`, `V = m g (y + e sin θ)`,
//! Lagrange's equations are
//!
//! ```text
//! m ẍ − m e sin θ θ̈                     = Q_x + m e cos θ θ̇²
//! m ÿ + m e cos θ θ̈                     = Q_y + m e sin θ θ̇² − m g
//! −m e sin θ ẍ + m e cos θ ÿ + (m e² + J_c) θ̈ = Q_θ − m g e cos θ
//! ```
//!
//! which are the paper's eq. (1) with the generalised forces written out: `Q_x, Q_y` are the
//! contact plus AMB forces and `Q_θ` is the moment of the contact forces about the
//! *geometric* centre, `−F_t r`, minus windage. (Written with the moment about the centre of
//! mass, `F_n e sin(α−θ) − F_t (r − e cos(α−θ))`, the third row reads
//! `J_c θ̈ = M_cm`; the printed eq. (1) mixes the two forms and has the sign of the gravity
//! term flipped, which would not conserve energy — the energy test checks our form.) The
//! 3×3 mass matrix is solved at each evaluation (Cholesky-free closed form through
//! nalgebra's `Matrix3::try_inverse`). It is symmetric positive definite, its determinant
//! `m² J_c` does not depend on `θ`; should the inverse still fail (a determinant that
//! evaluates to zero), the evaluation is an error (`SingularMassMatrix`), never a guess.
//! With `constant_speed` the drive holds `θ̈ = 0` and only the first two rows are used.
//!
//! # Contact
//!
//! The race centre is the housing position `(x_h, y_h)`; `d = |p − p_h|`, penetration
//! `δ = d − c_eff`, normal `n = (p − p_h)/d = (cos α, sin α)`, tangent `t = (−sin α, cos α)`.
//! For `δ > 0` the Hunt–Crossley law
//! `F_n = K δ^n (1 + ζ δ̇/δ̇₀)`, clamped to `F_n ≥ 0`, with `δ̇₀` the normal approach
//! velocity recorded just before the contact began (never below `min_impact_velocity`).
//! The dimensionless factor `ζ(c_r, n)` is calibrated once, in [`calibrate_damping`], by
//! integrating the non-dimensional impact `u'' = −u^n (1 + ζ u')`, `u'(0) = 1`, so that an
//! impact at `δ̇₀` on a rigid race rebounds with exactly `c_r` (the Lankarani–Nikravesh
//! closed form `ζ = 3(1 − c_r²)/4` is that calibration's first-order approximation and
//! gives 0.85 instead of 0.8). In a loaded permanent contact (pendulum, whirl) there is no
//! impact velocity; there the reference velocity is `max(δ̇₀, v_eq(δ))` with
//! `v_eq = sqrt(2 K δ^(n+1) / ((n + 1) m_r))`, the impact speed of the rotor that would store
//! the present elastic energy. During a real impact `v_eq(δ) ≤ δ̇₀`, so impacts are
//! unchanged, while the damping ratio of a heavily loaded contact stays that of an impact
//! instead of growing with the load (which would be unphysical over-damping and a very
//! stiff mode of the light TDB mass). Because the damping term carries the factor `δ^n`, the force is
//! continuous at contact onset and loss; see the integrator for the step treatment there.
//! Friction `F_t = μ(v) F_n tanh(v_slip / v₀)` with the Stribeck curve
//! `μ(v) = μ_k (1 + (μ_s/μ_k − 1) exp(−(v/v_s)²))` on the slip velocity
//! `v_slip = (v − v_h)·t + θ̇ r − ω_i R_i`, `R_i = r + c_eff`. The contact force on the rotor
//! is `−F_n n − F_t t`, on the race/housing the opposite.
//!
//! # Housing, race, thermal
//!
//! `m_h p̈_h = F_n n + F_t t − k_s p_h − c_s ṗ_h − F_s n_h` (the static weight of the TDB is
//! carried by the support preload and left out), with the stop at the travel `s`: for
//! `u = |p_h| − s > 0`, `n_h = p_h/|p_h|`, `F_s = max(0, k_st u + c_st min(1, u/u_r) u̇)`,
//! `u_r = STOP_DAMPING_RAMP · s`, continuous at `u = 0` (the damping ramps in), else 0. `J_i ω̇_i = F_t R_i − c_d ω_i − μ_b F_n d_m/2 ·
//! tanh(ω_i R_i / v₀)`, `ω̇_i = 0` while seized. Heat: `P_f = |F_t v_slip|`, `β P_f` plus the
//! race drag loss into the race node, `(1 − β) P_f` into the rotor sleeve node, both lose heat
//! to ambient/housing through the conductances. Clearance:
//! `c_eff = c − α_r r (T_r − T_amb) − α_i w_i (T_i − T_amb)` when `thermal_growth`, kept
//! within `[MIN_CLEARANCE_FRACTION · c, 2 c]`, where `c = clearance + clearance_wear` is the radial
//! clearance of the worn bore (the parameter `clearance` is the nominal, unworn value).

use nalgebra::{Matrix3, SVector, Vector3};

use crate::params::PlantParams;

/// Number of continuous states.
pub(crate) const N: usize = 13;
/// The continuous state vector.
pub(crate) type State = SVector<f64, N>;

pub(crate) const IX: usize = 0;
pub(crate) const IY: usize = 1;
pub(crate) const ITH: usize = 2;
pub(crate) const IVX: usize = 3;
pub(crate) const IVY: usize = 4;
pub(crate) const IW: usize = 5;
pub(crate) const IXH: usize = 6;
pub(crate) const IYH: usize = 7;
pub(crate) const IVXH: usize = 8;
pub(crate) const IVYH: usize = 9;
pub(crate) const IWI: usize = 10;
pub(crate) const ITI: usize = 11;
pub(crate) const ITR: usize = 12;

/// The thermally shrunk clearance never goes below this fraction of the cold clearance.
pub const MIN_CLEARANCE_FRACTION: f64 = 0.05;
/// The stop's damping ramps in over this fraction of `support_travel` of indentation.
pub const STOP_DAMPING_RAMP: f64 = 0.01;

/// The rotor's 3×3 mass matrix (of the rotor mass, unbalance and polar inertia) could not be
/// inverted at this rotor angle `θ` \[rad\]: its determinant, `m² J_c` in exact arithmetic,
/// evaluated to zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SingularMassMatrix {
    pub rotor_angle: f64,
}

/// Discrete inputs and memory the right-hand side depends on (constant over a step).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct Discrete {
    /// AMB force on the rotor centre \[N\].
    pub amb_fx: f64,
    /// AMB force on the rotor centre \[N\].
    pub amb_fy: f64,
    /// Hunt–Crossley reference impact velocity δ̇₀ \[m/s\].
    pub impact_velocity: f64,
    /// Inner race locked.
    pub race_locked: bool,
}

/// Everything about the contact at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct ContactState {
    pub in_contact: bool,
    /// Penetration δ \[m\] (negative: gap).
    pub penetration: f64,
    /// Normal approach velocity δ̇ \[m/s\].
    pub normal_velocity: f64,
    /// Unit normal `(cos α, sin α)` from the race centre to the rotor centre
    /// (`(1, 0)` when the centres coincide).
    pub nx: f64,
    pub ny: f64,
    /// Rotor centre relative to the race centre \[m\].
    pub rx: f64,
    pub ry: f64,
    /// Distance rotor centre – race centre \[m\].
    pub distance: f64,
    pub normal_force: f64,
    pub friction_force: f64,
    pub slip_velocity: f64,
    pub effective_clearance: f64,
    /// Rate of the contact angle dα/dt \[rad/s\] (from the relative motion; 0 at the centre).
    pub angle_rate: f64,
    /// Race drag torque \[N·m\].
    pub race_drag: f64,
    /// Frictional power \[W\].
    pub friction_power: f64,
}

/// The slip's stiff coupling at one state ([`Model::slip_coupling`]): the rank-one part
/// `k_f · b gᵀ` of the Jacobian, and `gᵀb` (< 0: the slip relaxes at the rate `−k_f gᵀb`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SlipCoupling {
    /// `∂F_t/∂v_slip` \[N·s/m\], > 0.
    pub kf: f64,
    /// `∂v_slip/∂y`.
    pub g: State,
    /// `∂ẏ/∂F_t`.
    pub b: State,
    /// `gᵀb` \[1/(kg)\]-like: the slip's acceleration per newton of friction, negative.
    pub gb: f64,
}

impl SlipCoupling {
    /// The relaxation rate of the slip, `−k_f gᵀb` \[1/s\].
    #[inline]
    pub fn rate(&self) -> f64 {
        -self.kf * self.gb
    }
}

/// Constants derived from the parameters once.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Model {
    pub m: f64,
    pub jc: f64,
    pub r: f64,
    /// Radial clearance of the worn bore at ambient temperature, `clearance + clearance_wear`.
    pub c: f64,
    pub e: f64,
    pub g: f64,
    pub constant_speed: bool,
    pub rotor_drag: f64,
    pub k: f64,
    pub n_exp: f64,
    pub damping_factor: f64,
    /// `2/((n + 1) m)`: `v_eq² = energy_velocity_factor · K δ^n · δ`.
    pub energy_velocity_factor: f64,
    pub mu: f64,
    pub stribeck_extra: f64,
    pub vs: f64,
    pub v0: f64,
    pub mu_t: f64,
    pub ji: f64,
    pub cd: f64,
    pub mub_half_dm: f64,
    pub rigid_support: bool,
    pub mh: f64,
    pub ks: f64,
    pub cs: f64,
    /// Radial travel of the housing to its stop \[m\].
    pub travel: f64,
    pub k_stop: f64,
    pub c_stop: f64,
    /// `1/(STOP_DAMPING_RAMP · travel)` \[1/m\].
    pub stop_ramp: f64,
    pub t_amb: f64,
    pub ci: f64,
    pub cr: f64,
    pub beta: f64,
    pub gi: f64,
    pub gr: f64,
    pub thermal_growth: bool,
    pub growth_r: f64,
    pub growth_i: f64,
    /// The rotor's share of a bound of the slip's mobility \[1/kg\] (`rotor_slip_mobility`).
    pub rotor_slip_mobility: f64,
}

/// `tanh`, returning ±1 exactly where it is 1 to double precision (|x| > 19.1).
#[inline]
fn fast_tanh(x: f64) -> f64 {
    if x.abs() > TANH_SATURATION {
        x.signum()
    } else {
        x.tanh()
    }
}

/// Beyond this `|x|`, `tanh x` is `±1` to double precision.
const TANH_SATURATION: f64 = 19.1;

/// Exit velocity of the non-dimensional Hunt–Crossley impact `u'' = −u^n (1 + ζ u')`,
/// `u(0) = 0`, `u'(0) = 1` (RK4; returns 0 if the contact never opens).
fn hc_restitution(zeta: f64, n: f64) -> f64 {
    let pow = |u: f64| -> f64 {
        let u = u.max(0.0);
        if n == 1.5 { u * u.sqrt() } else { u.powf(n) }
    };
    let f = |u: f64, v: f64| -> f64 { -pow(u) * (1.0 + zeta * v).max(0.0) };
    let h = 5e-3;
    let (mut u, mut v) = (0.0f64, 1.0f64);
    for _ in 0..40_000 {
        let k1u = v;
        let k1v = f(u, v);
        let k2u = v + 0.5 * h * k1v;
        let k2v = f(u + 0.5 * h * k1u, v + 0.5 * h * k1v);
        let k3u = v + 0.5 * h * k2v;
        let k3v = f(u + 0.5 * h * k2u, v + 0.5 * h * k2v);
        let k4u = v + h * k3v;
        let k4v = f(u + h * k3u, v + h * k3v);
        let un = u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if un <= 0.0 && vn < 0.0 {
            // Interpolate the exit velocity at u = 0.
            let s = u / (u - un);
            return -(v + s * (vn - v));
        }
        u = un;
        v = vn;
    }
    0.0
}

/// Hunt–Crossley damping factor `ζ` that gives restitution `c_r` for Hertz exponent `n`.
pub fn calibrate_damping(c_r: f64, n: f64) -> f64 {
    if c_r >= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while hc_restitution(hi, n) > c_r && hi < 1e3 {
        hi *= 2.0;
    }
    for _ in 0..34 {
        let mid = 0.5 * (lo + hi);
        if hc_restitution(mid, n) > c_r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A bound of `uᵀM⁻¹u`, `u = (−sin α, cos α, r)`, over every contact and rotor angle: with
/// `u = D w`, `D = diag(1, 1, r)` and `|w|² = 2`, it is `2 / λ_min(D⁻¹ M D⁻¹)` (the
/// eigenvalues do not depend on the rotor angle, so the matrix is taken at angle 0); `1/m`
/// with a driven spin (only the translation moves); infinite if the matrix is not positive
/// definite, so that no bound is taken from it.
fn rotor_slip_mobility(p: &PlantParams) -> f64 {
    let m = p.rotor_mass;
    if p.constant_speed {
        return 1.0 / m;
    }
    let (e, r) = (p.unbalance, p.journal_radius);
    let scaled = Matrix3::new(
        m,
        0.0,
        0.0,
        0.0,
        m,
        m * e / r,
        0.0,
        m * e / r,
        (p.rotor_polar_inertia + m * e * e) / (r * r),
    );
    let lambda_min = scaled.symmetric_eigenvalues().min();
    if lambda_min > 0.0 {
        2.0 / lambda_min
    } else {
        f64::INFINITY
    }
}

impl ContactState {
    /// Contact angle α = atan2(y, x) of the rotor centre relative to the race centre \[rad\].
    #[inline]
    pub fn angle(&self) -> f64 {
        self.ry.atan2(self.rx)
    }
}

impl Model {
    pub fn new(p: &PlantParams) -> Self {
        Model {
            m: p.rotor_mass,
            jc: p.rotor_polar_inertia,
            r: p.journal_radius,
            // The one place the wear enters: everything the model derives from `c` (contact,
            // thermal effective clearance, race radius, the clamp on thermal shrinkage, the
            // step limits) uses the worn bore; `p.clearance` stays the nominal value.
            c: p.worn_clearance(),
            e: p.unbalance,
            g: p.gravity,
            constant_speed: p.constant_speed,
            rotor_drag: p.rotor_drag_coefficient,
            k: p.contact_stiffness,
            n_exp: p.contact_exponent,
            damping_factor: calibrate_damping(p.restitution, p.contact_exponent),
            energy_velocity_factor: 2.0 / ((p.contact_exponent + 1.0) * p.rotor_mass),
            mu: p.friction_coefficient,
            stribeck_extra: p.stribeck_ratio - 1.0,
            vs: p.stribeck_velocity,
            v0: p.friction_regularization_velocity,
            mu_t: p.friction_temperature_coefficient,
            ji: p.race_inertia,
            cd: p.race_viscous_drag,
            mub_half_dm: p.race_load_drag_coefficient * 0.5 * p.race_pitch_diameter,
            rigid_support: p.rigid_support,
            mh: p.tdb_mass,
            ks: p.support_stiffness,
            cs: p.support_damping,
            travel: p.support_travel,
            k_stop: p.support_stop_stiffness,
            c_stop: p.support_stop_damping,
            stop_ramp: 1.0 / (STOP_DAMPING_RAMP * p.support_travel),
            t_amb: p.ambient_temperature,
            ci: p.race_heat_capacity,
            cr: p.rotor_heat_capacity,
            beta: p.heat_partition,
            gi: p.race_housing_conductance + p.race_convection_conductance,
            gr: p.rotor_convection_conductance,
            thermal_growth: p.thermal_growth,
            growth_r: p.rotor_expansion_coefficient * p.journal_radius,
            growth_i: p.race_expansion_coefficient * p.race_wall_thickness,
            rotor_slip_mobility: rotor_slip_mobility(p),
        }
    }

    /// Tangent stiffness of contact and support in series \[N/m\] at the larger of the rotor
    /// weight `m g` and 1 % of `K c^n` (the latter also stands in when there is no gravity),
    /// the stiffness whip locks onto; `docs/model.md`, section "Support".
    pub fn series_stiffness(&self) -> f64 {
        let load = (self.m * self.g).max(1e-2 * self.k * self.c.powf(self.n_exp));
        let delta = (load / self.k).powf(1.0 / self.n_exp);
        let kc = self.n_exp * self.k * delta.powf(self.n_exp - 1.0);
        if self.rigid_support {
            kc
        } else {
            1.0 / (1.0 / kc + 1.0 / self.ks)
        }
    }

    /// Natural angular frequency of the rotor on the loaded contact \[rad/s\].
    pub fn contact_frequency(&self) -> f64 {
        (self.series_stiffness() / self.m).sqrt()
    }

    /// Effective clearance after thermal growth \[m\].
    #[inline]
    pub fn effective_clearance(&self, y: &State) -> f64 {
        if self.thermal_growth {
            let c = self.c
                - self.growth_r * (y[ITR] - self.t_amb)
                - self.growth_i * (y[ITI] - self.t_amb);
            c.clamp(MIN_CLEARANCE_FRACTION * self.c, 2.0 * self.c)
        } else {
            self.c
        }
    }

    /// Friction coefficient at slip speed `v` \[m/s\] and race temperature \[K\].
    #[inline]
    fn friction_coefficient(&self, v: f64, t_race: f64) -> f64 {
        self.friction_coefficient_and_slope(v, t_race).0
    }

    /// The friction coefficient `μ(v, T_i)` and its slope `∂μ/∂v` \[s/m\].
    #[inline]
    fn friction_coefficient_and_slope(&self, v: f64, t_race: f64) -> (f64, f64) {
        let mut mu = self.mu;
        let mut slope = 0.0;
        if self.stribeck_extra != 0.0 {
            let q = v / self.vs;
            let e = (-q * q).exp();
            mu *= 1.0 + self.stribeck_extra * e;
            slope = self.mu * self.stribeck_extra * e * (-2.0 * q / self.vs);
        }
        if self.mu_t != 0.0 {
            let f = self.temperature_factor(t_race);
            mu *= f;
            slope *= f;
        }
        (mu, slope)
    }

    /// The temperature factor of the friction coefficient, `max(0, 1 + k_T (T_i − T_amb))`.
    #[inline]
    fn temperature_factor(&self, t_race: f64) -> f64 {
        (1.0 + self.mu_t * (t_race - self.t_amb)).max(0.0)
    }

    /// `K δ^n` for δ ≥ 0, fast path for n = 1.5.
    #[inline]
    fn hertz(&self, delta: f64) -> f64 {
        if self.n_exp == 1.5 {
            self.k * delta * delta.sqrt()
        } else {
            self.k * delta.powf(self.n_exp)
        }
    }

    /// Contact quantities at state `y`.
    #[inline]
    pub fn contact(&self, y: &State, d: &Discrete) -> ContactState {
        let rx = y[IX] - y[IXH];
        let ry = y[IY] - y[IYH];
        let vx = y[IVX] - y[IVXH];
        let vy = y[IVY] - y[IVYH];
        let c_eff = self.effective_clearance(y);
        let dist = (rx * rx + ry * ry).sqrt();
        let mut cs = ContactState {
            effective_clearance: c_eff,
            distance: dist,
            penetration: dist - c_eff,
            nx: 1.0,
            ny: 0.0,
            rx,
            ry,
            ..Default::default()
        };
        if dist > 0.0 {
            let nx = rx / dist;
            let ny = ry / dist;
            cs.nx = nx;
            cs.ny = ny;
            cs.normal_velocity = vx * nx + vy * ny;
            cs.angle_rate = (rx * vy - ry * vx) / (dist * dist);
            let ri = self.r + c_eff;
            let slip = (-ny * vx + nx * vy) + y[IW] * self.r - y[IWI] * ri;
            cs.slip_velocity = slip;
            if cs.penetration > 0.0 {
                cs.in_contact = true;
                let elastic = self.hertz(cs.penetration);
                // Reference velocity: the recorded impact velocity, or for a loaded
                // permanent contact the impact velocity that would store its elastic energy.
                let v_eq = (self.energy_velocity_factor * elastic * cs.penetration).sqrt();
                let v_ref = d.impact_velocity.max(v_eq);
                let fnorm =
                    (elastic * (1.0 + self.damping_factor * cs.normal_velocity / v_ref)).max(0.0);
                let mu = self.friction_coefficient(slip, y[ITI]);
                let ft = mu * fnorm * fast_tanh(slip / self.v0);
                cs.normal_force = fnorm;
                cs.friction_force = ft;
                cs.friction_power = (ft * slip).abs();
            }
            if !d.race_locked {
                cs.race_drag = self.cd * y[IWI]
                    + self.mub_half_dm * cs.normal_force * fast_tanh(y[IWI] * ri / self.v0);
            }
        }
        cs
    }

    /// Time derivative of the state (a convenience of the tests).
    #[cfg(test)]
    pub fn rhs(&self, y: &State, d: &Discrete) -> Result<State, SingularMassMatrix> {
        let mut dy = State::zeros();
        self.rhs_into(y, d, &mut dy)?;
        Ok(dy)
    }

    /// Writes the time derivative of the state into `dy` (the integrator's stage, in place).
    #[inline]
    pub fn rhs_into(
        &self,
        y: &State,
        d: &Discrete,
        dy: &mut State,
    ) -> Result<(), SingularMassMatrix> {
        let cs = self.contact(y, d);
        self.rhs_with(y, d, &cs, dy)
    }

    /// Writes the time derivative into `dy` and gives the contact it was computed with.
    #[inline]
    pub fn rhs_and_contact_into(
        &self,
        y: &State,
        d: &Discrete,
        dy: &mut State,
    ) -> Result<ContactState, SingularMassMatrix> {
        let cs = self.contact(y, d);
        self.rhs_with(y, d, &cs, dy)?;
        Ok(cs)
    }

    /// Time derivative given the already evaluated contact, into `dy`.
    #[inline]
    fn rhs_with(
        &self,
        y: &State,
        d: &Discrete,
        cs: &ContactState,
        dy: &mut State,
    ) -> Result<(), SingularMassMatrix> {
        *dy = State::zeros();
        let (sa, ca) = (cs.ny, cs.nx);
        // Contact force on the rotor: −F_n n − F_t t, t = (−sin α, cos α).
        let (fcx, fcy) = if cs.in_contact {
            (
                -cs.normal_force * ca + cs.friction_force * sa,
                -cs.normal_force * sa - cs.friction_force * ca,
            )
        } else {
            (0.0, 0.0)
        };
        let th = y[ITH];
        let w = y[IW];
        let (st, ct) = th.sin_cos();
        let me = self.m * self.e;
        let q1 = fcx + d.amb_fx + me * ct * w * w;
        let q2 = fcy + d.amb_fy + me * st * w * w - self.m * self.g;
        dy[IX] = y[IVX];
        dy[IY] = y[IVY];
        dy[ITH] = w;
        if self.constant_speed {
            dy[IVX] = q1 / self.m;
            dy[IVY] = q2 / self.m;
            dy[IW] = 0.0;
        } else {
            let q3 = -cs.friction_force * self.r - self.rotor_drag * w - me * self.g * ct;
            let q = Vector3::new(q1, q2, q3);
            let inverse = self
                .inverse_mass(st, ct)
                .ok_or(SingularMassMatrix { rotor_angle: th })?;
            let acc = inverse * q;
            dy[IVX] = acc[0];
            dy[IVY] = acc[1];
            dy[IW] = acc[2];
        }
        if !self.rigid_support {
            let (sx, sy) = self.stop_force(y);
            dy[IXH] = y[IVXH];
            dy[IYH] = y[IVYH];
            dy[IVXH] = (-fcx - self.ks * y[IXH] - self.cs * y[IVXH] - sx) / self.mh;
            dy[IVYH] = (-fcy - self.ks * y[IYH] - self.cs * y[IVYH] - sy) / self.mh;
        }
        if !d.race_locked {
            let ri = self.r + cs.effective_clearance;
            dy[IWI] = (cs.friction_force * ri - cs.race_drag) / self.ji;
        }
        let drag_loss = (cs.race_drag * y[IWI]).max(0.0);
        dy[ITI] =
            (self.beta * cs.friction_power + drag_loss - self.gi * (y[ITI] - self.t_amb)) / self.ci;
        dy[ITR] =
            ((1.0 - self.beta) * cs.friction_power - self.gr * (y[ITR] - self.t_amb)) / self.cr;
        Ok(())
    }

    /// The friction's dependence on the slip, linearised at `y` with its contact `cs`: the
    /// part of the Jacobian of the right-hand side that the slip relaxation makes stiff,
    /// `J_s = k_f · b gᵀ` with `g = ∂v_slip/∂y`, `b = ∂ẏ/∂F_t` and `k_f = ∂F_t/∂v_slip`
    /// (`docs/model.md`, section "Integration", "Stiff slip"). `None` out of contact, where
    /// the friction does not rise with the slip (saturated, or the falling Stribeck branch),
    /// and where a bound of the relaxation rate shows it below `at_least` \[1/s\] (before the
    /// mass matrix is solved).
    #[inline]
    pub fn slip_coupling(
        &self,
        y: &State,
        d: &Discrete,
        cs: &ContactState,
        at_least: f64,
    ) -> Option<SlipCoupling> {
        if !cs.in_contact || cs.normal_force <= 0.0 {
            return None;
        }
        // The slope is at most F_n μ_peak / v0: a falling Stribeck curve (μ_s > μ_k) only
        // lowers it; a rising one (μ_s < μ_k) adds at most μ_k |μ_s/μ_k − 1| v0/v_s (the
        // largest slope of its Gaussian is below 1/v_s). Most steps in contact end here, with
        // no transcendental function evaluated.
        let x = self.stribeck_extra;
        let mut mu_peak = self.mu * (1.0 + x.max(0.0) + (-x).max(0.0) * self.v0 / self.vs);
        if self.mu_t != 0.0 {
            mu_peak *= self.temperature_factor(y[ITI]);
        }
        let mobility = self.slip_mobility_bound(cs.effective_clearance, d.race_locked);
        if cs.normal_force * mu_peak / self.v0 * mobility < at_least {
            return None;
        }
        let s = cs.slip_velocity;
        let x = s / self.v0;
        if x.abs() > TANH_SATURATION {
            return None;
        }
        let th = x.tanh();
        let (mu, dmu) = self.friction_coefficient_and_slope(s, y[ITI]);
        let kf = cs.normal_force * (dmu * th + mu * (1.0 - th * th) / self.v0);
        // Also refuses a NaN.
        if kf.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return None;
        }
        if kf * mobility < at_least {
            return None;
        }
        let (sa, ca) = (cs.ny, cs.nx);
        let mut g = State::zeros();
        let mut b = State::zeros();
        // v_slip = (v − v_h)·t + Ω r − ω_i R_i, t = (−sin α, cos α).
        g[IVX] = -sa;
        g[IVY] = ca;
        g[IW] = self.r;
        // The force on the rotor is −F_t t and its moment −F_t r.
        if self.constant_speed {
            b[IVX] = sa / self.m;
            b[IVY] = -ca / self.m;
        } else {
            let (st, ct) = y[ITH].sin_cos();
            let acc = self.inverse_mass(st, ct)? * Vector3::new(sa, -ca, -self.r);
            b[IVX] = acc[0];
            b[IVY] = acc[1];
            b[IW] = acc[2];
        }
        if !self.rigid_support {
            g[IVXH] = sa;
            g[IVYH] = -ca;
            b[IVXH] = -sa / self.mh;
            b[IVYH] = ca / self.mh;
        }
        if !d.race_locked {
            let ri = self.r + cs.effective_clearance;
            g[IWI] = -ri;
            b[IWI] = ri / self.ji;
        }
        let gb = g.dot(&b);
        Some(SlipCoupling { kf, g, b, gb })
    }

    /// A bound of `−gᵀb` of [`Model::slip_coupling`] (the slip's acceleration per newton of
    /// friction) that needs no mass-matrix solve: the rotor's share bounded over every angle
    /// (`rotor_slip_mobility`), plus the housing's `1/m_h` and the race's `R_i²/J_i`.
    #[inline]
    fn slip_mobility_bound(&self, effective_clearance: f64, race_locked: bool) -> f64 {
        let mut bound = self.rotor_slip_mobility;
        if !self.rigid_support {
            bound += 1.0 / self.mh;
        }
        if !race_locked {
            let ri = self.r + effective_clearance;
            bound += ri * ri / self.ji;
        }
        bound
    }

    /// The inverse of the rotor's mass matrix at the rotor angle whose sine and cosine are
    /// `st`, `ct`; `None` if it is singular.
    #[inline]
    fn inverse_mass(&self, st: f64, ct: f64) -> Option<Matrix3<f64>> {
        let me = self.m * self.e;
        Matrix3::new(
            self.m,
            0.0,
            -me * st,
            0.0,
            self.m,
            me * ct,
            -me * st,
            me * ct,
            me * self.e + self.jc,
        )
        .try_inverse()
    }

    /// Indentation of the housing into its stop, `|p_h| − s` \[m\] (negative: the gap left).
    #[inline]
    pub fn stop_indentation(&self, y: &State) -> f64 {
        y[IXH].hypot(y[IYH]) - self.travel
    }

    /// The stop's force on the housing, pointing outward (`F_s n_h`; the housing feels its
    /// negative) \[N\]; zero within the travel.
    #[inline]
    fn stop_force(&self, y: &State) -> (f64, f64) {
        let rho = y[IXH].hypot(y[IYH]);
        let u = rho - self.travel;
        if u <= 0.0 {
            return (0.0, 0.0);
        }
        let (nx, ny) = (y[IXH] / rho, y[IYH] / rho);
        let u_dot = y[IVXH] * nx + y[IVYH] * ny;
        let ramp = (u * self.stop_ramp).min(1.0);
        let f = (self.k_stop * u + self.c_stop * ramp * u_dot).max(0.0);
        (f * nx, f * ny)
    }

    /// Mechanical energy: rotor kinetic + gravity potential, housing kinetic + support
    /// spring + stop spring, race kinetic, contact spring (elastic part) \[J\].
    pub fn mechanical_energy(&self, y: &State, d: &Discrete) -> f64 {
        let (st, ct) = y[ITH].sin_cos();
        let w = y[IW];
        let vcx = y[IVX] - self.e * st * w;
        let vcy = y[IVY] + self.e * ct * w;
        let mut e = 0.5 * self.m * (vcx * vcx + vcy * vcy) + 0.5 * self.jc * w * w;
        e += self.m * self.g * (y[IY] + self.e * st);
        e += 0.5 * self.mh * (y[IVXH] * y[IVXH] + y[IVYH] * y[IVYH]);
        e += 0.5 * self.ks * (y[IXH] * y[IXH] + y[IYH] * y[IYH]);
        let u = self.stop_indentation(y);
        if u > 0.0 && !self.rigid_support {
            e += 0.5 * self.k_stop * u * u;
        }
        e += 0.5 * self.ji * y[IWI] * y[IWI];
        let cs = self.contact(y, d);
        if cs.in_contact {
            e += self.k * cs.penetration.powf(self.n_exp + 1.0) / (self.n_exp + 1.0);
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc() -> Discrete {
        Discrete {
            amb_fx: 0.0,
            amb_fy: 0.0,
            impact_velocity: 0.1,
            race_locked: false,
        }
    }

    fn y0(p: &PlantParams) -> State {
        let mut y = State::zeros();
        y[IW] = p.initial_speed;
        y[ITI] = p.ambient_temperature;
        y[ITR] = p.ambient_temperature;
        y
    }

    #[test]
    fn damping_calibration_hits_restitution() {
        for n in [1.0, 10.0 / 9.0, 1.5] {
            assert_eq!(calibrate_damping(1.0, n), 0.0);
            for cr in [0.3, 0.5, 0.8, 0.95] {
                let z = calibrate_damping(cr, n);
                assert!((hc_restitution(z, n) - cr).abs() < 1e-6, "n {n} c_r {cr}");
            }
        }
        // Near c_r = 1 it agrees with Lankarani–Nikravesh, 3(1 − c_r²)/4.
        let z = calibrate_damping(0.98, 1.5);
        let ln = 0.75 * (1.0 - 0.98f64 * 0.98);
        assert!((z - ln).abs() < 0.05 * ln, "{z} vs {ln}");
    }

    #[test]
    fn free_flight_is_gravity_only_without_unbalance() {
        let p = PlantParams {
            unbalance: 0.0,
            rotor_drag_coefficient: 0.0,
            ..Default::default()
        };
        let m = Model::new(&p);
        let dy = m.rhs(&y0(&p), &disc()).unwrap();
        assert!((dy[IVY] + 9.81).abs() < 1e-12);
        assert!(dy[IVX].abs() < 1e-12);
        assert!(dy[IW].abs() < 1e-12);
    }

    #[test]
    fn contact_force_never_negative_and_friction_opposes_slip() {
        let p = PlantParams::default();
        let m = Model::new(&p);
        let mut y = y0(&p);
        y[IY] = -(p.clearance + 1e-6);
        y[IVY] = 5.0; // separating fast: damping would pull
        let cs = m.contact(&y, &disc());
        assert!(cs.in_contact);
        assert_eq!(cs.normal_force, 0.0);
        y[IVY] = -0.01;
        let cs = m.contact(&y, &disc());
        assert!(cs.normal_force > 0.0);
        // Rotor spins ccw, race at rest: positive slip, friction force positive (opposes).
        assert!(cs.slip_velocity > 0.0 && cs.friction_force > 0.0);
        let dy = m.rhs(&y, &disc()).unwrap();
        assert!(dy[IW] < 0.0, "friction must brake the rotor");
        assert!(dy[IWI] > 0.0, "friction must spin the race up");
    }

    #[test]
    fn mass_matrix_coupling_matches_cm_equations() {
        // With e ≠ 0 the centre-of-mass acceleration must equal the applied force / m.
        let p = PlantParams {
            unbalance: 1e-4,
            rotor_drag_coefficient: 0.0,
            ..Default::default()
        };
        let m = Model::new(&p);
        let mut y = y0(&p);
        y[ITH] = 0.7;
        let dy = m.rhs(&y, &disc()).unwrap();
        let (s, c) = 0.7f64.sin_cos();
        let w = y[IW];
        let acx = dy[IVX] - p.unbalance * (s * dy[IW] + c * w * w);
        let acy = dy[IVY] + p.unbalance * (c * dy[IW] - s * w * w);
        assert!(acx.abs() < 1e-9, "{acx}");
        assert!((acy + p.gravity).abs() < 1e-9, "{acy}");
        // No torque about the centre of mass: the spin stays constant.
        assert!(dy[IW].abs() < 1e-9, "{}", dy[IW]);
    }

    #[test]
    fn a_mass_matrix_that_cannot_be_inverted_is_an_error() {
        // Without polar inertia the determinant m² J_c is zero; with m = 1 kg at θ = 0 it
        // also evaluates to exactly zero.
        let p = PlantParams {
            rotor_mass: 1.0,
            unbalance: 1e-4,
            rotor_polar_inertia: 0.0,
            ..Default::default()
        };
        let m = Model::new(&p);
        let y = y0(&p);
        assert_eq!(
            m.rhs(&y, &disc()),
            Err(SingularMassMatrix { rotor_angle: 0.0 })
        );
        // A constant speed drive does not use the third row: nothing to invert.
        let driven = Model::new(&PlantParams {
            constant_speed: true,
            ..p
        });
        assert!(driven.rhs(&y, &disc()).is_ok());
    }

    #[test]
    fn the_slip_mobility_bound_is_above_the_exact_mobility_at_every_angle() {
        // At every rotor and contact angle the bound that spares the mass-matrix solve is at
        // least the exact -gᵀb: within a few per cent of it at the reference machine's
        // unbalance (the race dominates), within three times at a 2 mm unbalance, which couples
        // the rotor's rows and lowers the mass matrix's smallest eigenvalue.
        for (unbalance, constant_speed, within) in
            [(1e-6, false, 1.05), (2e-3, false, 3.0), (2e-3, true, 1.05)]
        {
            let p = PlantParams {
                unbalance,
                friction_coefficient: 0.3,
                constant_speed,
                ..Default::default()
            };
            let m = Model::new(&p);
            let d = disc();
            for k in 0..24 {
                let (a, th) = (k as f64 * 0.27, k as f64 * 0.61);
                let mut y = State::zeros();
                y[IX] = 1.01 * p.clearance * a.cos();
                y[IY] = 1.01 * p.clearance * a.sin();
                y[ITH] = th;
                y[ITI] = p.ambient_temperature;
                y[ITR] = p.ambient_temperature;
                let cs = m.contact(&y, &d);
                let exact = -m
                    .slip_coupling(&y, &d, &cs, 0.0)
                    .expect("rolling contact")
                    .gb;
                let bound = m.slip_mobility_bound(cs.effective_clearance, d.race_locked);
                assert!(
                    bound >= exact && bound < within * exact,
                    "{bound} vs {exact} at {k}"
                );
            }
        }
    }
}
