//! Parameters of the rotor–TDB plant: the reference machine and the relations between
//! parameters the plant needs.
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
/// The ranges in the field documentation are those of RotorTdb's `modelDescription.xml`, where
/// they are decided (its FMU refuses a value outside them when it is set); the defaults are its
/// start values, which a test of RotorTdb compares field by field.
/// [`PlantParams::validate`] checks only what no single range can say: the relations between
/// parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantParams {
    // ---------------------------------------------------------------- rotor
    /// Rotor mass `m_r` \[kg\], range [0.01, 1e5]. Default 10.
    pub rotor_mass: f64,
    /// Polar moment of inertia about the centre of mass `J_c` \[kg·m²\], range [1e-9, 1e4].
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
    /// Rotor centre x at t = 0, relative to the TDB centre \[m\], range [−5e-3, 5e-3] and
    /// |(x, y)| < clearance + clearance_wear.
    /// Default 0 (centred by the AMB just before it fails).
    pub initial_x: f64,
    /// Rotor centre y (vertical, up) at t = 0 \[m\], range [−5e-3, 5e-3]. Default 0.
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
    /// Radial travel of the housing on its support at which it meets its stop \[m\], range
    /// [1e-6, 1]. Default 1.5e-4: the radial gap of the cartridge's damper rings in its
    /// housing bore, chosen so that clearance, travel and the contact's valid deflection
    /// together stay inside the magnetic bearing's air gap of about twice the TDB clearance
    /// (`docs/model.md`, section "Support").
    pub support_travel: f64,
    /// Stiffness of the stop the housing meets at `support_travel` \[N/m\], range
    /// [1e4, 1e12]. Default 2e9 (steel housing shoulder, 20 times the support).
    pub support_stop_stiffness: f64,
    /// Damping of the stop \[N·s/m\], range [0, 1e7], ramped in over the first 1 % of
    /// `support_travel` of the stop's indentation so that the stop force stays continuous.
    /// Default 5e4 (damping ratio ≈ 0.4 of the TDB mass on the stop).
    pub support_stop_damping: f64,

    // ---------------------------------------------------------------- validity
    /// Normal contact force up to which the Hertz law holds \[N\], range [1, 1e9]: the TDB's
    /// static load rating, at which its most loaded contact reaches the elastic limit of
    /// bearing steel (4.2 GPa). The contact deflection is valid up to
    /// `(contact_load_limit / contact_stiffness)^(1/contact_exponent)`. Default 8.7e3 (the
    /// point contact of steel with the default `contact_stiffness` at 4.2 GPa; 57 µm).
    pub contact_load_limit: f64,
    /// Highest race or rotor sleeve temperature for which the thermal model holds \[K\], range
    /// [1, 2000]. Default 473.15 (200 °C, the upper end of the tempering temperatures of
    /// through-hardened bearing steel: a race hotter than it softens).
    pub temperature_limit: f64,

    // ---------------------------------------------------------------- thermal
    /// Ambient and housing temperature `T_amb` \[K\], range [1, 2000]. Default 293.15. It is
    /// also the temperature at which `clearance` is given.
    pub ambient_temperature: f64,
    /// Inner race temperature at t = 0 \[K\], range [1, 2000]. Default 293.15.
    pub initial_race_temperature: f64,
    /// Rotor sleeve temperature at t = 0 \[K\], range [1, 2000]. Default 293.15.
    pub initial_rotor_temperature: f64,
    /// Heat capacity of the inner race node `C_i` \[J/K\], range [1e-3, 1e7]. Default 25
    /// (≈ 55 g of bearing steel).
    pub race_heat_capacity: f64,
    /// Heat capacity of the rotor sleeve node `C_r` \[J/K\], range [1e-3, 1e7]. Default 150.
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
    /// Smallest integrator step before `advance_to` fails \[s\], range [1e-16, 1e-6], below
    /// `max_step`. Default 1e-12.
    pub min_step: f64,
    /// Most integrator steps (accepted plus rejected) in one communication step (one
    /// `advance_to` call, a pending step taken back included) \[-\], range [1, 2^31).
    /// Default 200 000: more than 10 times what any reference scenario needs at a 10 ms
    /// communication step, and room for the costliest full-rub corner at 1 ms; `docs/model.md`,
    /// section "Integration", gives the measurement.
    pub max_steps_per_communication_step: u32,
    /// `true` (default): the integrator keeps its own step across communication points while
    /// the AMB forces stay the same and the points inside a step are read from its continuous
    /// extension; `false`: every communication point ends an integrator step, the stepping of
    /// earlier versions. See `docs/model.md`, section "Communication points".
    pub dense_output: bool,
    /// `true` (default): a step that the friction's relaxation of the slip would limit is a
    /// linearly implicit Rosenbrock–W step; `false`: every step is explicit (Dormand–Prince),
    /// the reference the implicit steps are checked against. See `docs/model.md`, section
    /// "Stiff slip".
    pub implicit_slip: bool,

    // ---------------------------------------------------------------- orbit truth
    /// Length of the trailing window over which `orbit_truth` is decided \[s\],
    /// range [1e-3, 10]. Default 0.1.
    pub truth_window: f64,
    /// Contact duty (fraction of the window in contact) at and above which the contact
    /// counts as permanent (pendulum or full rub); below it, with some contact, the response
    /// is rub and bouncing \[-\], range [0, 1]. Default 0.9.
    pub truth_duty_threshold: f64,
    /// Span of the unwrapped contact angle within the window, in turns, at and above which a
    /// permanent contact is full rub rather than pendulum vibration \[-\], range [0, 100].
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
            support_travel: 1.5e-4,
            support_stop_stiffness: 2e9,
            support_stop_damping: 5e4,
            contact_load_limit: 8.7e3,
            temperature_limit: 473.15,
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
            max_steps_per_communication_step: 200_000,
            dense_output: true,
            implicit_slip: true,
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

/// The heaviest rotor per kilogram of TDB housing (on a compliant support): a rolling bearing
/// carries, by its static load rating, at most about 6·10⁴ N per kilogram of its own mass, so
/// one that carries the weight of a rotor weighs at least 1.6·10⁻⁴ of it; the housing that
/// holds it weighs more. 10⁴ leaves a factor 1.6 to spare.
pub const MAX_ROTOR_TO_HOUSING_MASS: f64 = 1e4;

/// The heaviest rotor per kilogram of free inner race, the race's inertia referred to its bore
/// (`race_inertia / R_i²`, at least the ring's own mass): the inner ring is about a third of
/// its bearing, so at least about 5·10⁻⁵ of the rotor the bearing carries (see
/// [`MAX_ROTOR_TO_HOUSING_MASS`]). 10⁵ leaves a factor 5 to spare.
pub const MAX_ROTOR_TO_RACE_MASS: f64 = 1e5;

/// The smallest radius of gyration of the rotor about its axis, as a fraction of the journal
/// radius: the rotor passes through its journal, and a solid shaft of the journal's radius
/// has 0.71 of it; even a rotor with only 2 % of its mass in a sleeve at the journal radius
/// has 0.14. A tenth leaves room for hollow and slender rotors.
pub const MIN_GYRATION_TO_JOURNAL: f64 = 0.1;

/// The most damping of the housing on its support, as a ratio to critical damping: elastomer
/// rings, squeeze films and friction dampers of TDB supports give tenths, seldom more than 1;
/// far beyond, a dashpot only locks the housing (the motion left is a creep over
/// `support_damping / support_stiffness`) while the relaxation of its velocity over
/// `tdb_mass / support_damping` sets the step. 100 leaves two orders of magnitude to spare.
pub const MAX_SUPPORT_DAMPING_RATIO: f64 = 100.0;

/// A parameter that breaks a relation with others the plant needs.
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

impl PlantParams {
    /// Checks the relations between parameters that the plant needs and that no range of a
    /// single parameter can express, each a named check with its own message:
    /// [`initial_position_inside_the_bore`](Self::initial_position_inside_the_bore),
    /// [`min_step_below_max_step`](Self::min_step_below_max_step),
    /// [`housing_carries_the_rotor`](Self::housing_carries_the_rotor),
    /// [`race_carries_the_rotor`](Self::race_carries_the_rotor),
    /// [`rotor_inertia_fits_the_journal`](Self::rotor_inertia_fits_the_journal) and
    /// [`support_damping_ratio_plausible`](Self::support_damping_ratio_plausible). The ranges of single
    /// parameters are RotorTdb's `modelDescription.xml`'s, checked where values are set.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.initial_position_inside_the_bore()?;
        self.min_step_below_max_step()?;
        self.housing_carries_the_rotor()?;
        self.race_carries_the_rotor()?;
        self.rotor_inertia_fits_the_journal()?;
        self.support_damping_ratio_plausible()
    }

    /// The rotor's radius of gyration about its axis, `sqrt(rotor_polar_inertia /
    /// rotor_mass)`, is at least [`MIN_GYRATION_TO_JOURNAL`] of the journal radius.
    /// `docs/model.md`, section "Machines the ranges cover".
    pub fn rotor_inertia_fits_the_journal(&self) -> Result<(), ParamError> {
        let k_min = MIN_GYRATION_TO_JOURNAL * self.journal_radius;
        let least = self.rotor_mass * k_min * k_min;
        if self.rotor_polar_inertia >= least {
            return Ok(());
        }
        Err(ParamError {
            name: "rotor_polar_inertia",
            value: self.rotor_polar_inertia,
            expected: format!(
                "at least rotor_mass · ({MIN_GYRATION_TO_JOURNAL} · journal_radius)² = {least:e} \
                 kg·m² for rotor_mass = {} kg and journal_radius = {} m: a radius of gyration \
                 of at least a tenth of the journal radius, not {:e} m (the journal sleeve and \
                 the shaft under it alone give more); lighter, the spin relaxes under friction \
                 and drag faster than anything in the machine and sets the integrator's step",
                self.rotor_mass,
                self.journal_radius,
                (self.rotor_polar_inertia / self.rotor_mass).sqrt()
            ),
        })
    }

    /// On a compliant support, the housing's damping ratio
    /// `support_damping / (2 sqrt(support_stiffness · tdb_mass))` is at most
    /// [`MAX_SUPPORT_DAMPING_RATIO`]. `docs/model.md`, section "Machines the ranges cover".
    pub fn support_damping_ratio_plausible(&self) -> Result<(), ParamError> {
        if self.rigid_support {
            return Ok(());
        }
        let critical = 2.0 * (self.support_stiffness * self.tdb_mass).sqrt();
        let ratio = self.support_damping / critical;
        if ratio <= MAX_SUPPORT_DAMPING_RATIO {
            return Ok(());
        }
        Err(ParamError {
            name: "support_damping",
            value: self.support_damping,
            expected: format!(
                "at most {MAX_SUPPORT_DAMPING_RATIO} times the critical damping \
                 2 sqrt(support_stiffness · tdb_mass) = {critical:e} N·s/m of the housing \
                 (support_stiffness = {} N/m, tdb_mass = {} kg), that is at most {:e} N·s/m: \
                 at a damping ratio of {ratio:.3e} the dashpot holds the housing still (a rigid \
                 support, rigid_support) while its velocity relaxes in tdb_mass / \
                 support_damping = {:e} s, which sets the integrator's step",
                self.support_stiffness,
                self.tdb_mass,
                MAX_SUPPORT_DAMPING_RATIO * critical,
                self.tdb_mass / self.support_damping
            ),
        })
    }

    /// On a compliant support, the TDB housing is at least [`MAX_ROTOR_TO_HOUSING_MASS`]
    /// times lighter than the rotor: `tdb_mass ≥ rotor_mass / MAX_ROTOR_TO_HOUSING_MASS`.
    /// `docs/model.md`, section "Machines the ranges cover", gives the argument.
    pub fn housing_carries_the_rotor(&self) -> Result<(), ParamError> {
        let least = self.rotor_mass / MAX_ROTOR_TO_HOUSING_MASS;
        if self.rigid_support || self.tdb_mass >= least {
            return Ok(());
        }
        let ratio = self.rotor_mass / self.tdb_mass;
        Err(ParamError {
            name: "tdb_mass",
            value: self.tdb_mass,
            expected: format!(
                "a TDB housing of at least rotor_mass / {MAX_ROTOR_TO_HOUSING_MASS:e} = {least:e} kg \
                 for rotor_mass = {} kg (a bearing that carries a rotor weighs more than about \
                 1e-4 of it); at rotor_mass / tdb_mass = {ratio:.3e} the housing rings {:.3e} times \
                 faster on the contact than the rotor and that mode sets the integrator's step \
                 (or set rigid_support)",
                self.rotor_mass,
                ratio.sqrt()
            ),
        })
    }

    /// A free race is heavy enough for the rotor it carries: its inertia referred to its bore,
    /// `race_inertia / (journal_radius + clearance + clearance_wear)²`, is at least
    /// `rotor_mass / MAX_ROTOR_TO_RACE_MASS`. Not checked for a race seized from the start,
    /// whose inertia does not enter. `docs/model.md`, section "Machines the ranges cover".
    pub fn race_carries_the_rotor(&self) -> Result<(), ParamError> {
        if self.race_seized || self.race_seize_time == 0.0 {
            return Ok(());
        }
        let bore = self.journal_radius + self.worn_clearance();
        let referred = self.race_inertia / (bore * bore);
        let least = self.rotor_mass / MAX_ROTOR_TO_RACE_MASS;
        if referred >= least {
            return Ok(());
        }
        Err(ParamError {
            name: "race_inertia",
            value: self.race_inertia,
            expected: format!(
                "a race inertia of at least (rotor_mass / {MAX_ROTOR_TO_RACE_MASS:e}) · R_i² = \
                 {:e} kg·m² for rotor_mass = {} kg and the race bore R_i = journal_radius + \
                 clearance + clearance_wear = {bore:e} m: referred to its bore the race weighs \
                 {referred:e} kg, {:.3e} times less than the rotor (the inner ring of a bearing \
                 that carries a rotor weighs more than about 1e-5 of it); lighter, the race's \
                 friction relaxation under the rotor's load sets the integrator's step (or set \
                 race_seized)",
                least * bore * bore,
                self.rotor_mass,
                self.rotor_mass / referred
            ),
        })
    }

    /// The rotor starts inside the worn bore: `sqrt(initial_x² + initial_y²) <
    /// clearance + clearance_wear`.
    pub fn initial_position_inside_the_bore(&self) -> Result<(), ParamError> {
        let r0 = self.initial_x.hypot(self.initial_y);
        let bore = self.worn_clearance();
        if r0 < bore {
            return Ok(());
        }
        let bound = if self.clearance_wear == 0.0 {
            "clearance"
        } else {
            "clearance + clearance_wear"
        };
        Err(ParamError {
            name: "initial_x",
            value: self.initial_x,
            expected: format!(
                "an initial position inside the clearance: sqrt(initial_x² + initial_y²) = {r0:e} m must be < {bound} = {bore:e} m"
            ),
        })
    }

    /// The integrator's smallest step is below its largest: `min_step < max_step`.
    pub fn min_step_below_max_step(&self) -> Result<(), ParamError> {
        if self.min_step < self.max_step {
            return Ok(());
        }
        Err(ParamError {
            name: "min_step",
            value: self.min_step,
            expected: format!("a value below max_step = {:e} s", self.max_step),
        })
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
    fn initial_position_outside_the_bore_is_rejected_by_name() {
        let p = PlantParams {
            initial_y: -3e-4,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e, p.initial_position_inside_the_bore().unwrap_err());
        assert_eq!(e.name, "initial_x");
        let s = e.to_string();
        assert!(
            s.contains("initial_x") && s.contains("3e-4 m") && s.contains("clearance = 2.5e-4 m"),
            "{s}"
        );
        // On the worn bore the limit is clearance + clearance_wear, and says so.
        let worn = PlantParams {
            clearance_wear: 1e-4,
            ..p.clone()
        };
        worn.validate().unwrap();
        let beyond = PlantParams {
            initial_y: -3.5e-4,
            ..worn
        };
        let e = beyond.validate().unwrap_err().to_string();
        assert!(e.contains("clearance + clearance_wear = 3.5e-4 m"), "{e}");
    }

    #[test]
    fn min_step_at_or_above_max_step_is_rejected_by_name() {
        let p = PlantParams {
            min_step: 1e-6,
            max_step: 1e-6,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e, p.min_step_below_max_step().unwrap_err());
        assert_eq!((e.name, e.value), ("min_step", 1e-6));
        assert!(e.to_string().contains("below max_step = 1e-6 s"), "{e}");
        PlantParams {
            max_step: 1.1e-6,
            ..p
        }
        .validate()
        .unwrap();
    }

    #[test]
    fn a_housing_too_light_for_its_rotor_is_refused_with_the_ratio() {
        // The 93 t rotor on a 23 g housing of a random draw.
        let p = PlantParams {
            rotor_mass: 9.3e4,
            tdb_mass: 0.023,
            race_inertia: 10.0,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e, p.housing_carries_the_rotor().unwrap_err());
        assert_eq!((e.name, e.value), ("tdb_mass", 0.023));
        let m = e.to_string();
        assert!(m.contains("at least rotor_mass / 1e4 = 9.3e0 kg"), "{m}");
        assert!(m.contains("rotor_mass / tdb_mass = 4.043e6"), "{m}");
        // At the ratio it passes; a rigid support has no housing to ring.
        PlantParams {
            tdb_mass: 9.3,
            ..p.clone()
        }
        .housing_carries_the_rotor()
        .unwrap();
        PlantParams {
            tdb_mass: 9.2,
            ..p.clone()
        }
        .housing_carries_the_rotor()
        .unwrap_err();
        PlantParams {
            rigid_support: true,
            ..p
        }
        .housing_carries_the_rotor()
        .unwrap();
    }

    #[test]
    fn a_race_too_light_for_its_rotor_is_refused_unless_it_is_seized() {
        // The 356 t rotor of a random draw on the reference machine's 2e-5 kg·m² race.
        let p = PlantParams {
            rotor_mass: 3.56e5,
            rotor_polar_inertia: 1e4,
            tdb_mass: 1e4,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e, p.race_carries_the_rotor().unwrap_err());
        assert_eq!(e.name, "race_inertia");
        let m = e.to_string();
        assert!(
            m.contains("R_i = journal_radius + clearance + clearance_wear = 2.525e-2 m"),
            "{m}"
        );
        assert!(m.contains("rotor_mass = 356000 kg"), "{m}");
        // The least inertia the message gives is accepted, a little less is not.
        let bore: f64 = 0.025 + 2.5e-4;
        let least = 3.56e5 / MAX_ROTOR_TO_RACE_MASS * bore * bore;
        assert!(m.contains(&format!("{least:e} kg·m²")), "{m}");
        PlantParams {
            race_inertia: least * 1.001,
            ..p.clone()
        }
        .validate()
        .unwrap();
        PlantParams {
            race_inertia: least * 0.999,
            ..p.clone()
        }
        .validate()
        .unwrap_err();
        // A seized race's inertia does not enter; one seizing later does.
        PlantParams {
            race_seized: true,
            ..p.clone()
        }
        .validate()
        .unwrap();
        PlantParams {
            race_seize_time: 0.0,
            ..p.clone()
        }
        .validate()
        .unwrap();
        PlantParams {
            race_seize_time: 0.1,
            ..p
        }
        .validate()
        .unwrap_err();
    }

    #[test]
    fn a_rotor_without_the_inertia_of_its_journal_is_refused() {
        // A random draw: 2.5e-8 kg·m² for 10 kg on a 36 mm journal (radius of gyration 50 µm).
        let p = PlantParams {
            rotor_polar_inertia: 2.5e-8,
            journal_radius: 0.036,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e, p.rotor_inertia_fits_the_journal().unwrap_err());
        assert_eq!(e.name, "rotor_polar_inertia");
        let k_min = 0.1f64 * 0.036;
        let least = 10.0 * k_min * k_min;
        let m = e.to_string();
        assert!(m.contains(&format!("= {least:e} kg·m²")), "{m}");
        let k = (2.5e-8f64 / 10.0).sqrt();
        assert!(m.contains(&format!("not {k:e} m")), "{m}");
        PlantParams {
            rotor_polar_inertia: least,
            ..p.clone()
        }
        .validate()
        .unwrap();
        PlantParams {
            rotor_polar_inertia: 0.99 * least,
            ..p
        }
        .validate()
        .unwrap_err();
    }

    #[test]
    fn a_support_damped_far_beyond_critical_is_refused() {
        // Critical damping of the reference housing: 2 sqrt(1e8 · 2) = 2.83e4 N·s/m.
        let critical = 2.0 * (1e8f64 * 2.0).sqrt();
        let p = PlantParams {
            support_damping: 101.0 * critical,
            ..Default::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e, p.support_damping_ratio_plausible().unwrap_err());
        assert_eq!(e.name, "support_damping");
        let m = e.to_string();
        assert!(m.contains("damping ratio of 1.010e2"), "{m}");
        assert!(
            m.contains("tdb_mass = 2 kg") && m.contains("support_stiffness = 100000000 N/m"),
            "{m}"
        );
        PlantParams {
            support_damping: 99.0 * critical,
            ..p.clone()
        }
        .validate()
        .unwrap();
        PlantParams {
            rigid_support: true,
            ..p
        }
        .validate()
        .unwrap();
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
