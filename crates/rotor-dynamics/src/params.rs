//! Parameters of the rotor–TDB plant: the reference machine, ranges and validation.
//!
//! Every field of [`PlantParams`] is an FMU parameter of RotorTdb and a key of the scenario
//! JSON files (`scenarios/*.json`), with the same snake_case name. All values are SI.

use core::fmt;

use serde::{Deserialize, Serialize};

/// All physical, thermal, initial-condition, integrator, truth-window and sensor parameters.
///
/// The default is the *reference machine*: a laboratory-scale horizontal AMB rotor of 10 kg
/// with 25 mm journals in ball-bearing touchdown bearings with 0.25 mm radial clearance,
/// dropped at 200 Hz (12 000 r/min). It resembles the laboratory AMB touchdown test rigs
/// (tens of kilograms, 10 000–30 000 r/min) that are built as scaled stand-ins for
/// machines such as the HTR-10 helium blower rotor (≈ 240 kg, 5400 r/min); `docs/model.md`,
/// section "The plant", gives the model these parameters enter.
///
/// Ranges in the field documentation are what [`PlantParams::validate`] accepts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantParams {
    // ---------------------------------------------------------------- rotor
    /// Rotor mass `m_r` \[kg\], range (0.01, 1e5]. Default 10.
    pub rotor_mass: f64,
    /// Polar moment of inertia about the centre of mass `J_c` \[kg·m²\], range (0, 1e4].
    /// Default 0.02 (shaft with a small disc).
    pub rotor_polar_inertia: f64,
    /// Journal (rotor sleeve) radius `r` at the TDB \[m\], range [1e-3, 1]. Default 0.025.
    pub journal_radius: f64,
    /// Radial clearance `c` between journal and TDB inner race bore at ambient temperature
    /// \[m\], range [1e-5, 5e-3]. Default 2.5e-4. This is the nominal (datasheet) value, the
    /// one the OrbitIdentifier is given as its own copy; the bore the rotor meets is
    /// `clearance + clearance_wear`.
    pub clearance: f64,
    /// Wear of the TDB, added to the radial clearance \[m\], range [0, 1e-3]. Default 0.
    /// The contact, the thermal effective clearance (and its `effective_clearance` output),
    /// the orbit truth and the initial-position check all use the worn radial clearance
    /// `clearance + clearance_wear`; `clearance` stays the nominal value.
    pub clearance_wear: f64,
    /// Mass unbalance eccentricity `e` (centre of mass from geometric centre) \[m\],
    /// range [0, 1e-3]. Default 1e-6 (balance grade ≈ G1 at 200 Hz: a precision-balanced
    /// laboratory rotor).
    pub unbalance: f64,
    /// Gravitational acceleration `g`, acting in −y \[m/s²\], range [0, 100]. Default 9.81.
    pub gravity: f64,
    /// Spin speed at t = 0 \[rad/s\], range [0, 1e5]. Default 1256.637 (200 Hz).
    pub initial_speed: f64,
    /// `false`: the rotor coasts down (spin is a free degree of freedom, slowed by friction
    /// and windage). `true`: a drive holds the spin at `initial_speed` (θ̈ = 0, the drive
    /// supplies whatever torque that takes). Default false.
    pub constant_speed: bool,
    /// Viscous windage/drag torque coefficient on the rotor spin \[N·m·s\], range [0, 10].
    /// Default 1e-5.
    pub rotor_drag_coefficient: f64,
    /// Rotor angle θ_r at t = 0 (direction of the unbalance from +x) \[rad\], range [−1e3, 1e3].
    /// Default 0.
    pub initial_rotor_angle: f64,
    /// Rotor centre x at t = 0, relative to the TDB centre \[m\],
    /// |(x, y)| < clearance + clearance_wear.
    /// Default 0 (centred by the AMB just before it fails).
    pub initial_x: f64,
    /// Rotor centre y (vertical, up) at t = 0 \[m\]. Default 0.
    pub initial_y: f64,
    /// Rotor centre x velocity at t = 0 \[m/s\], range [−10, 10]. Default 0.
    pub initial_vx: f64,
    /// Rotor centre y velocity at t = 0 \[m/s\], range [−10, 10]. Default 0.
    pub initial_vy: f64,

    // ---------------------------------------------------------------- contact
    /// Hertz contact stiffness `K` of the journal–race contact, `F = K δ^n` \[N/m^n\],
    /// range [1e4, 1e14]. Default 2e10 (ball-bearing TDB: ≈ 5e7 N/m tangent stiffness at
    /// the rotor weight).
    pub contact_stiffness: f64,
    /// Hertz exponent `n` \[-\], range [1, 2]. 1.5 for a ball bearing (default), ≈ 10/9 roller.
    pub contact_exponent: f64,
    /// Coefficient of restitution `c_r` of the Hunt–Crossley hysteretic damping
    /// \[-\], range [0.3, 1]. 1 is an elastic contact. Default 0.5.
    pub restitution: f64,
    /// Lower bound on the impact velocity `δ̇₀` used by the Hunt–Crossley law \[m/s\],
    /// range [1e-5, 10]: keeps grazing and permanent contacts from getting unbounded damping.
    /// Default 0.05 (the free-drop impact speed `sqrt(2 g c)` of the reference machine is 0.07).
    pub min_impact_velocity: f64,

    // ---------------------------------------------------------------- friction
    /// Kinetic (Coulomb) friction coefficient `μ_k` between journal and race \[-\],
    /// range [0, 2]. Default 0.1.
    pub friction_coefficient: f64,
    /// Static-to-kinetic friction ratio `μ_s/μ_k` of the Stribeck curve \[-\], range [1, 5].
    /// Default 1 (plain regularised Coulomb).
    pub stribeck_ratio: f64,
    /// Stribeck velocity `v_s` \[m/s\], range [1e-4, 100]. Default 0.1.
    pub stribeck_velocity: f64,
    /// Regularisation velocity `v₀` of `tanh(v_slip/v₀)` \[m/s\], range [1e-5, 1]. Default
    /// 0.05 (0.16 % of the 31 m/s journal surface speed; see the crate docs for why).
    pub friction_regularization_velocity: f64,
    /// Linear temperature dependence of μ: `μ(T) = μ (1 + k (T_race − T_amb))`, clamped to
    /// ≥ 0 \[1/K\], range [−0.1, 0.1]. Default 0.
    pub friction_temperature_coefficient: f64,

    // ---------------------------------------------------------------- TDB inner race
    /// Inner race polar moment of inertia `J_i` (race plus the share of balls and cage)
    /// \[kg·m²\], range [1e-7, 10]. Default 2e-5.
    pub race_inertia: f64,
    /// Viscous drag coefficient on the inner race `c_d` \[N·m·s\], range [0, 1]. Default 2e-6.
    pub race_viscous_drag: f64,
    /// Load-dependent drag coefficient `μ_b` of the rolling elements \[-\], range [0, 0.1]:
    /// drag torque `μ_b F_n d_m/2`. Default 0.002.
    pub race_load_drag_coefficient: f64,
    /// Pitch diameter `d_m` of the TDB rolling elements \[m\], range [1e-3, 2]. Default 0.038.
    pub race_pitch_diameter: f64,
    /// Inner race speed at t = 0 \[rad/s\], range [−1e5, 1e5]. Default 0 (race at rest).
    pub initial_race_speed: f64,
    /// `true`: the inner race is seized (locked) from the start. Default false.
    pub race_seized: bool,
    /// Time at which the inner race seizes and stays locked \[s\]; negative means never.
    /// Default −1.
    pub race_seize_time: f64,

    // ---------------------------------------------------------------- support
    /// `true`: the TDB is held rigidly (no support compliance, the housing DOF are frozen).
    /// Default false.
    pub rigid_support: bool,
    /// Effective mass of the TDB with its cartridge/housing moving on the support \[kg\],
    /// range [1e-3, 1e5]. Default 2.
    pub tdb_mass: f64,
    /// Support (housing) stiffness `k_s`, in series with the contact \[N/m\], range
    /// [1e4, 1e10]. Default 1e8.
    pub support_stiffness: f64,
    /// Support (housing/damper) damping `c_s` \[N·s/m\], range [0, 1e7]. Default 2e3.
    pub support_damping: f64,

    // ---------------------------------------------------------------- thermal
    /// Ambient and housing temperature `T_amb` \[K\], range [1, 2000]. Default 293.15. It is
    /// also the temperature at which `clearance` is given.
    pub ambient_temperature: f64,
    /// Inner race temperature at t = 0 \[K\], range [1, 2000]. Default 293.15.
    pub initial_race_temperature: f64,
    /// Rotor sleeve temperature at t = 0 \[K\], range [1, 2000]. Default 293.15.
    pub initial_rotor_temperature: f64,
    /// Heat capacity of the inner race node `C_i` \[J/K\], range (0, 1e7]. Default 25
    /// (≈ 55 g of bearing steel).
    pub race_heat_capacity: f64,
    /// Heat capacity of the rotor sleeve node `C_r` \[J/K\], range (0, 1e7]. Default 150.
    pub rotor_heat_capacity: f64,
    /// Share `β` of the frictional heat that flows into the race (the rest into the rotor
    /// sleeve) \[-\], range [0, 1]. Default 0.5 (steel on steel, equal effusivities).
    pub heat_partition: f64,
    /// Conductance from the race to the housing (held at `T_amb`) \[W/K\], range [0, 1e5].
    /// Default 1.
    pub race_housing_conductance: f64,
    /// Convective conductance `hA` from the race to ambient \[W/K\], range [0, 1e5].
    /// Default 0.05.
    pub race_convection_conductance: f64,
    /// Convective (plus shaft conduction) conductance from the rotor sleeve to ambient
    /// \[W/K\], range [0, 1e5]. Default 0.5.
    pub rotor_convection_conductance: f64,
    /// `true`: thermal growth of race and rotor shrinks the clearance. Default true.
    pub thermal_growth: bool,
    /// Linear expansion coefficient of the race \[1/K\], range [0, 1e-4]. Default 1.2e-5.
    pub race_expansion_coefficient: f64,
    /// Linear expansion coefficient of the rotor sleeve \[1/K\], range [0, 1e-4].
    /// Default 1.2e-5.
    pub rotor_expansion_coefficient: f64,
    /// Radial wall thickness of the inner race \[m\], range [0, 0.5]: a constrained hot race
    /// grows inward by `α_i w_i ΔT_i`. Default 0.005.
    pub race_wall_thickness: f64,

    // ---------------------------------------------------------------- integrator
    /// Relative tolerance of the Dormand–Prince 5(4) error control \[-\], range [1e-12, 1e-2].
    /// Default 1e-5.
    pub rel_tol: f64,
    /// Absolute tolerance on displacements \[m\], range [1e-15, 1e-5]; velocities, angles and
    /// temperatures get tolerances scaled from it (see the integrator docs). Default 1e-8 (4e-5 of the clearance).
    pub abs_tol: f64,
    /// Largest integrator step \[s\], range [1e-7, 0.1]. Default 1e-3.
    pub max_step: f64,
    /// Smallest integrator step before `advance_to` fails \[s\], range [1e-16, 1e-6].
    /// Default 1e-12.
    pub min_step: f64,
    /// Most integrator steps (accepted plus rejected) in one `advance_to` call \[-\],
    /// range [1, 2^31). Default 50 000 000.
    pub max_steps: u32,

    // ---------------------------------------------------------------- orbit truth
    /// Length of the trailing window over which `orbit_truth` is decided \[s\],
    /// range [1e-3, 10]. Default 0.1.
    pub truth_window: f64,
    /// Contact duty (fraction of the window in contact) at and above which the contact
    /// counts as permanent (pendulum or full rub); below it, with some contact, the response
    /// is rub and bouncing \[-\], range (0, 1]. Default 0.9.
    pub truth_duty_threshold: f64,
    /// Span of the unwrapped contact angle within the window, in turns, at and above which a
    /// permanent contact is full rub rather than pendulum vibration \[-\], range (0, 100].
    /// Default 1.
    pub truth_whirl_turns: f64,

    // ---------------------------------------------------------------- sensor
    /// Standard deviation of the Gaussian noise added to the `x`, `y` outputs \[m\],
    /// range [0, 1e-2]. Default 0 (no noise).
    pub sensor_noise_std: f64,
    /// Seed of the deterministic noise generator; same seed, same noise. Any value.
    /// Default 1.
    pub noise_seed: i32,
    /// Zero offset of the x displacement sensor \[m\], range [−5e-3, 5e-3]. Default 0. The
    /// sensors are zeroed on the AMB's magnetic centre, which need not be the TDB centre.
    ///
    /// The sensors read `x = sensor_offset_x + sensor_gain_x · (x_true + runout_x) + noise_x`
    /// (y alike), with the runout vector
    /// `sensor_runout · (cos(θ_r + sensor_runout_phase), sin(θ_r + sensor_runout_phase))`
    /// and the noise of `sensor_noise_std` added last. None of the sensor parameters changes
    /// the physics, `x_true`, `y_true` or the orbit truth.
    pub sensor_offset_x: f64,
    /// Zero offset of the y displacement sensor \[m\], range [−5e-3, 5e-3]. Default 0.
    pub sensor_offset_y: f64,
    /// Sensitivity of the x displacement sensor \[-\], range [0.5, 2]. Default 1.
    pub sensor_gain_x: f64,
    /// Sensitivity of the y displacement sensor \[-\], range [0.5, 2]. Default 1.
    pub sensor_gain_y: f64,
    /// Amplitude of the runout of the sensor target (electrical and mechanical) \[m\], range
    /// [0, 1e-3]: a line at the spin frequency that turns with the rotor angle θ_r (so it
    /// follows the coast-down). Default 0.
    pub sensor_runout: f64,
    /// Phase of the runout relative to the rotor angle θ_r \[rad\], range [−1e3, 1e3].
    /// Default 0.
    pub sensor_runout_phase: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            rotor_mass: 10.0,
            rotor_polar_inertia: 0.02,
            journal_radius: 0.025,
            clearance: 2.5e-4,
            clearance_wear: 0.0,
            unbalance: 1e-6,
            gravity: 9.81,
            initial_speed: 2.0 * core::f64::consts::PI * 200.0,
            constant_speed: false,
            rotor_drag_coefficient: 1e-5,
            initial_rotor_angle: 0.0,
            initial_x: 0.0,
            initial_y: 0.0,
            initial_vx: 0.0,
            initial_vy: 0.0,
            contact_stiffness: 2e10,
            contact_exponent: 1.5,
            restitution: 0.5,
            min_impact_velocity: 0.05,
            friction_coefficient: 0.1,
            stribeck_ratio: 1.0,
            stribeck_velocity: 0.1,
            friction_regularization_velocity: 0.05,
            friction_temperature_coefficient: 0.0,
            race_inertia: 2e-5,
            race_viscous_drag: 2e-6,
            race_load_drag_coefficient: 0.002,
            race_pitch_diameter: 0.038,
            initial_race_speed: 0.0,
            race_seized: false,
            race_seize_time: -1.0,
            rigid_support: false,
            tdb_mass: 2.0,
            support_stiffness: 1e8,
            support_damping: 2e3,
            ambient_temperature: 293.15,
            initial_race_temperature: 293.15,
            initial_rotor_temperature: 293.15,
            race_heat_capacity: 25.0,
            rotor_heat_capacity: 150.0,
            heat_partition: 0.5,
            race_housing_conductance: 1.0,
            race_convection_conductance: 0.05,
            rotor_convection_conductance: 0.5,
            thermal_growth: true,
            race_expansion_coefficient: 1.2e-5,
            rotor_expansion_coefficient: 1.2e-5,
            race_wall_thickness: 0.005,
            rel_tol: 1e-5,
            abs_tol: 1e-8,
            max_step: 1e-3,
            min_step: 1e-12,
            max_steps: 50_000_000,
            truth_window: 0.1,
            truth_duty_threshold: 0.9,
            truth_whirl_turns: 1.0,
            sensor_noise_std: 0.0,
            noise_seed: 1,
            sensor_offset_x: 0.0,
            sensor_offset_y: 0.0,
            sensor_gain_x: 1.0,
            sensor_gain_y: 1.0,
            sensor_runout: 0.0,
            sensor_runout_phase: 0.0,
        }
    }
}

/// A parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// The parameter name (the FMU variable / JSON key).
    pub name: &'static str,
    /// The value that arrived.
    pub value: f64,
    /// What was expected, with unit.
    pub expected: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter `{}` = {} is invalid: expected {}",
            self.name, self.value, self.expected
        )
    }
}

impl std::error::Error for ParamError {}

/// `lo <= v <= hi` (or `lo < v` when `open_lo`), finite.
fn check(
    name: &'static str,
    v: f64,
    lo: f64,
    hi: f64,
    open_lo: bool,
    unit: &str,
) -> Result<(), ParamError> {
    let ok_lo = if open_lo { v > lo } else { v >= lo };
    if v.is_finite() && ok_lo && v <= hi {
        Ok(())
    } else {
        let lb = if open_lo { '(' } else { '[' };
        Err(ParamError {
            name,
            value: v,
            expected: format!("a finite value in {lb}{lo:e}, {hi:e}] {unit}"),
        })
    }
}

impl PlantParams {
    /// Checks every parameter against its documented range and the cross-checks (initial
    /// position inside the clearance, tolerances ordered).
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        check("rotor_mass", p.rotor_mass, 0.01, 1e5, true, "kg")?;
        check(
            "rotor_polar_inertia",
            p.rotor_polar_inertia,
            0.0,
            1e4,
            true,
            "kg·m²",
        )?;
        check("journal_radius", p.journal_radius, 1e-3, 1.0, false, "m")?;
        check("clearance", p.clearance, 1e-5, 5e-3, false, "m")?;
        check("clearance_wear", p.clearance_wear, 0.0, 1e-3, false, "m")?;
        check("unbalance", p.unbalance, 0.0, 1e-3, false, "m")?;
        check("gravity", p.gravity, 0.0, 100.0, false, "m/s²")?;
        check("initial_speed", p.initial_speed, 0.0, 1e5, false, "rad/s")?;
        check(
            "rotor_drag_coefficient",
            p.rotor_drag_coefficient,
            0.0,
            10.0,
            false,
            "N·m·s",
        )?;
        check(
            "initial_rotor_angle",
            p.initial_rotor_angle,
            -1e3,
            1e3,
            false,
            "rad",
        )?;
        check("initial_x", p.initial_x, -5e-3, 5e-3, false, "m")?;
        check("initial_y", p.initial_y, -5e-3, 5e-3, false, "m")?;
        let r0 = p.initial_x.hypot(p.initial_y);
        let bore = p.worn_clearance();
        if r0 >= bore {
            let bound = if p.clearance_wear == 0.0 {
                "clearance"
            } else {
                "clearance + clearance_wear"
            };
            return Err(ParamError {
                name: "initial_x",
                value: p.initial_x,
                expected: format!(
                    "an initial position inside the clearance: sqrt(initial_x² + initial_y²) = {r0:e} m must be < {bound} = {bore:e} m"
                ),
            });
        }
        check("initial_vx", p.initial_vx, -10.0, 10.0, false, "m/s")?;
        check("initial_vy", p.initial_vy, -10.0, 10.0, false, "m/s")?;
        check(
            "contact_stiffness",
            p.contact_stiffness,
            1e4,
            1e14,
            false,
            "N/m^n",
        )?;
        check(
            "contact_exponent",
            p.contact_exponent,
            1.0,
            2.0,
            false,
            "(dimensionless)",
        )?;
        check(
            "restitution",
            p.restitution,
            0.3,
            1.0,
            false,
            "(dimensionless)",
        )?;
        check(
            "min_impact_velocity",
            p.min_impact_velocity,
            1e-5,
            10.0,
            false,
            "m/s",
        )?;
        check(
            "friction_coefficient",
            p.friction_coefficient,
            0.0,
            2.0,
            false,
            "(dimensionless)",
        )?;
        check(
            "stribeck_ratio",
            p.stribeck_ratio,
            1.0,
            5.0,
            false,
            "(dimensionless)",
        )?;
        check(
            "stribeck_velocity",
            p.stribeck_velocity,
            1e-4,
            100.0,
            false,
            "m/s",
        )?;
        check(
            "friction_regularization_velocity",
            p.friction_regularization_velocity,
            1e-5,
            1.0,
            false,
            "m/s",
        )?;
        check(
            "friction_temperature_coefficient",
            p.friction_temperature_coefficient,
            -0.1,
            0.1,
            false,
            "1/K",
        )?;
        check("race_inertia", p.race_inertia, 1e-7, 10.0, false, "kg·m²")?;
        check(
            "race_viscous_drag",
            p.race_viscous_drag,
            0.0,
            1.0,
            false,
            "N·m·s",
        )?;
        check(
            "race_load_drag_coefficient",
            p.race_load_drag_coefficient,
            0.0,
            0.1,
            false,
            "(dimensionless)",
        )?;
        check(
            "race_pitch_diameter",
            p.race_pitch_diameter,
            1e-3,
            2.0,
            false,
            "m",
        )?;
        check(
            "initial_race_speed",
            p.initial_race_speed,
            -1e5,
            1e5,
            false,
            "rad/s",
        )?;
        if !p.race_seize_time.is_finite() {
            return Err(ParamError {
                name: "race_seize_time",
                value: p.race_seize_time,
                expected: "a finite time in s (negative: never)".into(),
            });
        }
        check("tdb_mass", p.tdb_mass, 1e-3, 1e5, false, "kg")?;
        check(
            "support_stiffness",
            p.support_stiffness,
            1e4,
            1e10,
            false,
            "N/m",
        )?;
        check(
            "support_damping",
            p.support_damping,
            0.0,
            1e7,
            false,
            "N·s/m",
        )?;
        check(
            "ambient_temperature",
            p.ambient_temperature,
            1.0,
            2000.0,
            false,
            "K",
        )?;
        check(
            "initial_race_temperature",
            p.initial_race_temperature,
            1.0,
            2000.0,
            false,
            "K",
        )?;
        check(
            "initial_rotor_temperature",
            p.initial_rotor_temperature,
            1.0,
            2000.0,
            false,
            "K",
        )?;
        check(
            "race_heat_capacity",
            p.race_heat_capacity,
            0.0,
            1e7,
            true,
            "J/K",
        )?;
        check(
            "rotor_heat_capacity",
            p.rotor_heat_capacity,
            0.0,
            1e7,
            true,
            "J/K",
        )?;
        check(
            "heat_partition",
            p.heat_partition,
            0.0,
            1.0,
            false,
            "(dimensionless)",
        )?;
        check(
            "race_housing_conductance",
            p.race_housing_conductance,
            0.0,
            1e5,
            false,
            "W/K",
        )?;
        check(
            "race_convection_conductance",
            p.race_convection_conductance,
            0.0,
            1e5,
            false,
            "W/K",
        )?;
        check(
            "rotor_convection_conductance",
            p.rotor_convection_conductance,
            0.0,
            1e5,
            false,
            "W/K",
        )?;
        check(
            "race_expansion_coefficient",
            p.race_expansion_coefficient,
            0.0,
            1e-4,
            false,
            "1/K",
        )?;
        check(
            "rotor_expansion_coefficient",
            p.rotor_expansion_coefficient,
            0.0,
            1e-4,
            false,
            "1/K",
        )?;
        check(
            "race_wall_thickness",
            p.race_wall_thickness,
            0.0,
            0.5,
            false,
            "m",
        )?;
        check("rel_tol", p.rel_tol, 1e-12, 1e-2, false, "(dimensionless)")?;
        check("abs_tol", p.abs_tol, 1e-15, 1e-5, false, "m")?;
        check("max_step", p.max_step, 1e-7, 0.1, false, "s")?;
        check("min_step", p.min_step, 1e-16, 1e-6, false, "s")?;
        if p.min_step >= p.max_step {
            return Err(ParamError {
                name: "min_step",
                value: p.min_step,
                expected: format!("a value below max_step = {:e} s", p.max_step),
            });
        }
        if p.max_steps == 0 || p.max_steps > i32::MAX as u32 {
            return Err(ParamError {
                name: "max_steps",
                value: p.max_steps as f64,
                expected: "an integer in [1, 2147483647] (steps)".into(),
            });
        }
        check("truth_window", p.truth_window, 1e-3, 10.0, false, "s")?;
        check(
            "truth_duty_threshold",
            p.truth_duty_threshold,
            0.0,
            1.0,
            true,
            "(dimensionless)",
        )?;
        check(
            "truth_whirl_turns",
            p.truth_whirl_turns,
            0.0,
            100.0,
            true,
            "turns",
        )?;
        check(
            "sensor_noise_std",
            p.sensor_noise_std,
            0.0,
            1e-2,
            false,
            "m",
        )?;
        check(
            "sensor_offset_x",
            p.sensor_offset_x,
            -5e-3,
            5e-3,
            false,
            "m",
        )?;
        check(
            "sensor_offset_y",
            p.sensor_offset_y,
            -5e-3,
            5e-3,
            false,
            "m",
        )?;
        check(
            "sensor_gain_x",
            p.sensor_gain_x,
            0.5,
            2.0,
            false,
            "(dimensionless)",
        )?;
        check(
            "sensor_gain_y",
            p.sensor_gain_y,
            0.5,
            2.0,
            false,
            "(dimensionless)",
        )?;
        check("sensor_runout", p.sensor_runout, 0.0, 1e-3, false, "m")?;
        check(
            "sensor_runout_phase",
            p.sensor_runout_phase,
            -1e3,
            1e3,
            false,
            "rad",
        )?;
        Ok(())
    }

    /// The radial clearance of the worn bore the rotor meets, `clearance + clearance_wear`
    /// \[m\] (at ambient temperature, before thermal growth).
    pub fn worn_clearance(&self) -> f64 {
        self.clearance + self.clearance_wear
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid() {
        PlantParams::default().validate().unwrap();
    }

    #[test]
    fn error_names_parameter_value_and_expectation() {
        let p = PlantParams {
            clearance: -1.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.name, "clearance");
        assert_eq!(e.value, -1.0);
        let s = e.to_string();
        assert!(
            s.contains("clearance") && s.contains("-1") && s.contains(" m"),
            "{s}"
        );
    }

    #[test]
    fn nan_is_rejected() {
        let p = PlantParams {
            friction_coefficient: f64::NAN,
            ..Default::default()
        };
        assert_eq!(p.validate().unwrap_err().name, "friction_coefficient");
    }

    #[test]
    fn initial_position_outside_clearance_is_rejected() {
        let p = PlantParams {
            initial_y: -3e-4,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert!(e.expected.contains("clearance"), "{e}");
    }

    #[test]
    fn sensor_and_wear_ranges_are_checked_by_name() {
        /// Name, setter, values accepted, values refused.
        type Case = (
            &'static str,
            fn(&mut PlantParams, f64),
            &'static [f64],
            &'static [f64],
        );
        let cases: [Case; 7] = [
            (
                "clearance_wear",
                |p, v| p.clearance_wear = v,
                &[0.0, 1e-3],
                &[-1e-9, 1.1e-3],
            ),
            (
                "sensor_offset_x",
                |p, v| p.sensor_offset_x = v,
                &[-5e-3, 5e-3],
                &[-5.1e-3, 5.1e-3],
            ),
            (
                "sensor_offset_y",
                |p, v| p.sensor_offset_y = v,
                &[-5e-3, 5e-3],
                &[-5.1e-3, 5.1e-3],
            ),
            (
                "sensor_gain_x",
                |p, v| p.sensor_gain_x = v,
                &[0.5, 2.0],
                &[0.0, 0.49, 2.01],
            ),
            (
                "sensor_gain_y",
                |p, v| p.sensor_gain_y = v,
                &[0.5, 2.0],
                &[-1.0, 0.49, 2.01],
            ),
            (
                "sensor_runout",
                |p, v| p.sensor_runout = v,
                &[0.0, 1e-3],
                &[-1e-9, 1.1e-3],
            ),
            (
                "sensor_runout_phase",
                |p, v| p.sensor_runout_phase = v,
                &[-1e3, 1e3],
                &[-1.1e3, 1.1e3],
            ),
        ];
        for (name, set, good, bad) in cases {
            for &v in good {
                let mut p = PlantParams::default();
                set(&mut p, v);
                p.validate().unwrap_or_else(|e| panic!("{name} = {v}: {e}"));
            }
            for &v in bad.iter().chain(&[f64::NAN, f64::INFINITY]) {
                let mut p = PlantParams::default();
                set(&mut p, v);
                assert_eq!(p.validate().unwrap_err().name, name, "{name} = {v}");
            }
        }
    }

    #[test]
    fn json_round_trip_and_unknown_keys() {
        let p = PlantParams::default();
        let s = serde_json::to_string(&p).unwrap();
        let q: PlantParams = serde_json::from_str(&s).unwrap();
        assert_eq!(p, q);
        let partial: PlantParams = serde_json::from_str(r#"{"rotor_mass": 20.0}"#).unwrap();
        assert_eq!(partial.rotor_mass, 20.0);
        assert_eq!(partial.clearance, p.clearance);
        assert!(serde_json::from_str::<PlantParams>(r#"{"rotor_mas": 20.0}"#).is_err());
    }
}
