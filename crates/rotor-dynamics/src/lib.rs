//! RotorTdb plant: a horizontal rigid rotor dropping onto its touchdown bearings (TDB).
//!
//! The model is the rotor–TDB thermo-dynamic model of the orbit-identification paper
//! (`docs/model.md`, section "The plant", with the equations as implemented): the exact
//! coupled 3-DOF Lagrange equations of the unbalanced rotor,
//! Hertz contact with Hunt–Crossley hysteretic damping (calibrated to the restitution) against the inner race, which
//! sits on a support (stiffness and damping in series with the contact), regularised
//! Coulomb/Stribeck friction on the true slip velocity, the inner race as its own rotational
//! degree of freedom (inertia, viscous and load-dependent drag, seizing), a lumped thermal
//! model (race and rotor sleeve nodes) whose growth shrinks the clearance, AMB force input
//! and optional Gaussian sensor noise. See [`model`] for the equations, [`plant`] for the
//! integrator treatment of contact and the saved state, [`truth`] for the orbit-truth rule;
//! the Dormand–Prince stepper is the private `integrator` module.
//!
//! # Stiffness and efficiency choices
//!
//! The integrator is explicit (Dormand–Prince 5(4)), so the fastest linearised time scale
//! sets the largest stable step. Two of them are chosen on purpose:
//!
//! - the friction regularisation `tanh(v_slip/v₀)` acts like a viscous coupling of slope
//!   `μ F_n / v₀` between journal and race; against the race's effective mass
//!   `J_i/R_i² ≈ 0.03 kg` the time constant is `J_i v₀ /(R_i² μ F_n)`. With
//!   `v₀ = 0.05 m/s` (0.16 % of the journal surface speed, so sliding friction is fully
//!   developed for every slip that matters) it is ≈ 0.15 ms at the rotor weight, instead of
//!   ≈ 3 µs with `v₀ = 1e-3 m/s`, which would only shave the already negligible rolling slip;
//! - the contact is Hertzian (`K = 2e10 N/m^1.5`, ≈ 1e8 N/m tangent stiffness at the load
//!   the step control assumes, the larger of the weight and 1 % of `K c^1.5`) in series
//!   with a `1e8 N/m` support, which together give ≈ 5.1e7 N/m and a ≈ 360 Hz rotor-on-TDB
//!   frequency (well clear of the 200 Hz spin, so the unbalance does not drive a contact
//!   resonance), rather than a 1e9 N/m penalty; the Hunt–Crossley
//!   damping uses an impact velocity of at least 0.05 m/s so that a heavily loaded
//!   permanent contact is not over-damped (that would be a stiff mode on the TDB mass).
//!
//! Both are within the ranges of the literature `docs/model.md` cites and keep a 1 s drop of
//! the reference machine at a few thousand steps per simulated second.
//!
//! # Reference machine (the defaults)
//!
//! A laboratory-scale horizontal AMB rotor: 10 kg, `J_c` = 0.02 kg·m², journal radius
//! 25 mm, radial clearance 0.25 mm, dropped from the centre at 200 Hz (12 000 r/min) with
//! 1 µm unbalance; ball-bearing TDB (Hertz `K` = 2e10 N/m^1.5, restitution 0.5,
//! μ = 0.1, light free inner race `J_i` = 2e-5 kg·m²) on a 2 kg cartridge with a
//! 1e8 N/m, 2e3 N·s/m support. It resembles the laboratory touchdown test rigs built as
//! scaled stand-ins for machines such as the HTR-10 helium blower (≈ 240 kg, 5400 r/min);
//! dropped, it settles into pendulum vibration at ≈ 31 Hz (`sqrt(g/c)`).
//!
//! # Notes for the FMU wrapper
//!
//! - [`Plant::new`] validates and calibrates the contact damping (≈ 1 ms); call it at
//!   instantiation / exit of initialisation, not per step. All [`PlantParams`] are fixed for
//!   the life of a plant: to change one, build a new plant (a seize *time* is a parameter,
//!   so seizing mid-run needs no change). The only inputs are the AMB forces,
//!   [`Plant::set_amb_force`], which may change at any communication point.
//! - [`Plant::advance_to`] hits `t_end` exactly, allocates nothing and may take any
//!   communication step (it sub-steps internally). A repeated `t_end` is a no-op.
//! - `Clone` is a complete snapshot (FMU state get/set); `Serialize`/`Deserialize` give the
//!   serialised FMU state: the parameters and what evolves, the derived constants rebuilt
//!   from the parameters when deserialised (use a format that round-trips `f64` exactly,
//!   e.g. postcard, or serde_json with `float_roundtrip`). A plant deserialised from bytes
//!   that may have been altered must pass [`Plant::check_restored`] before it is stepped.
//! - `orbit_truth.code()` is the integer FMU output; `in_contact` is a Boolean output.
#![forbid(unsafe_code)]

mod integrator;
pub mod model;
pub mod params;
pub mod plant;
mod rng;
pub mod truth;
pub mod validity;

pub use orbit_class::OrbitClass;
pub use params::{ParamError, PlantParams};
pub use plant::{Outputs, Plant, PlantError, RestoreError, SNAPSHOT_FORMAT, StepStats};
pub use truth::WindowStats;
