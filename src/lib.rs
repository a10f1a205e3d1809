//! **OrbitIdentifier**: an FMI 2.0 Co-Simulation unit that identifies the orbit response of a
//! rotor on its touchdown bearings from its displacements `x`, `y`.
//!
//! The identification itself is the [`orbit_id`] crate; this crate maps its settings and
//! decision onto the variables of `modelDescription.xml` and resamples the inputs.
//!
//! # Sampling
//!
//! The identifier samples its inputs at `sample_rate`, on the grid `t_k = t_start + k /
//! sample_rate`, whatever the communication step. A step from `t` to `t + h` pushes every grid
//! sample in its interval, so a long step pushes many samples and a step shorter than the
//! sample period may push none. How the value at `t_k` is formed is set by
//! `input_interpolation`:
//!
//! * `0` (hold, default): samples in `[t, t + h)` take the inputs set for the communication
//!   point `t` (zero-order hold, no delay). Exact when the master's step is the sample period.
//! * `1` (linear): samples in `[t_prev, t)` are interpolated linearly between the inputs of the
//!   previous communication point `t_prev` and those of `t`. This is exact for signals linear
//!   between communication points, at the price of one communication step of delay.
//!
//! `orbit_class`, `confidence` and `touchdown` may change at any sample (the short analyses);
//! the other outputs change when an analysis completes (every `hop` samples once the window
//! has filled). All are `discrete`.
#![deny(unsafe_code)]

use fmu_export::{Environment, EventLog, FmuModel, ModelInfo, StepOutcome};
use orbit_id::{Decision, Detector, Settings, Taper};
use serde::{Deserialize, Serialize};

/// The code generated from `modelDescription.xml`: GUID, value references, variable table and
/// the `Variables` struct.
#[allow(dead_code, clippy::all)]
pub mod model_description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use model_description::{Parameters, Variables};

/// Most grid samples one communication step may push (seconds of work, about 10^4 s of
/// signal at the default 10 kHz); a longer step is refused with `fmi2Error`.
pub const MAX_SAMPLES_PER_STEP: f64 = 1e8;

/// How samples between communication points are formed (`input_interpolation`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interpolation {
    Hold,
    Linear,
}

/// The OrbitIdentifier model: the detector and the resampling state.
#[derive(Clone, Serialize, Deserialize)]
pub struct OrbitIdentifier {
    detector: Detector,
    interpolation: Interpolation,
    start_time: f64,
    sample_rate: f64,
    /// Index of the next grid sample to push.
    next_sample: u64,
    /// Inputs at the previous communication point (linear interpolation).
    previous: Option<(f64, f64, f64)>,
}

/// The detector settings from the FMU parameters: physics-derived defaults for `clearance`
/// and `sample_rate`, each overridden where its parameter is not 0 (or differs from the
/// derived value, for the ratios). The export layer keeps every parameter inside its XML
/// range; what no range can say, [`Settings::validate`] checks.
pub fn settings_from(p: &Parameters) -> Result<Settings, String> {
    let mut s = if p.pendulum_frequency > 0.0 {
        Settings::derived_with_pendulum(p.clearance, p.sample_rate, p.pendulum_frequency)
    } else {
        Settings::derived(p.clearance, p.sample_rate)
    };
    if let Some(w) = given(p.window_len) {
        s = s.with_window_len(w);
    }
    if let Some(h) = given(p.hop) {
        s.hop = h;
    }
    s.taper = Taper::from_code(p.taper).ok_or_else(|| {
        format!(
            "parameter `taper` = {}, expected 0 (rectangular) or 1 (Hann)",
            p.taper
        )
    })?;
    s.no_touchdown_ratio = p.no_touchdown_ratio;
    s.contact_ratio = p.contact_ratio;
    s.shortfall_ratio = p.shortfall_ratio;
    if p.split_frequency > 0.0 {
        s.split_frequency = p.split_frequency;
    }
    s.amplitude_split = p.amplitude_split;
    s.centroid_split = p.centroid_split;
    if p.peak_threshold > 0.0 {
        s.peak_threshold = p.peak_threshold;
    }
    if p.min_line_amplitude > 0.0 {
        s.min_line_amplitude = p.min_line_amplitude;
    }
    // The XML keeps hysteresis ≥ 1.
    s.hysteresis = u32::try_from(p.hysteresis).unwrap_or(1);
    s.bore_estimation = p.bore_estimation;
    s.bore_tolerance = p.bore_tolerance;
    s.early_decision = p.early_decision;
    s.validate().map_err(|e| format!("parameter {e}"))?;
    Ok(s)
}

/// A count of samples where 0 asks for the derived value (the XML keeps counts ≥ 0).
fn given(count: i32) -> Option<usize> {
    usize::try_from(count).ok().filter(|&n| n > 0)
}

/// How samples between communication points are formed, from `input_interpolation`.
fn interpolation_from(p: &Parameters) -> Result<Interpolation, String> {
    match p.input_interpolation {
        0 => Ok(Interpolation::Hold),
        1 => Ok(Interpolation::Linear),
        v => Err(format!(
            "parameter `input_interpolation` = {v}, expected 0 (hold) or 1 (linear)"
        )),
    }
}

fn write_outputs(vars: &mut Variables, d: &Decision, det: &Detector) {
    vars.orbit_class = d.class.code();
    vars.touchdown = d.touchdown;
    vars.mean_radius_ratio = d.mean_radius_ratio;
    vars.dominant_frequency = d.dominant_frequency;
    vars.whirl_frequency = d.whirl_frequency;
    vars.confidence = d.confidence;
    vars.ready = d.ready;
    vars.raw_class = d.raw_class.code();
    vars.paper_class = d.paper_class.code();
    vars.horizontal_amplitude_ratio = d.horizontal_amplitude_ratio;
    vars.centroid_ratio = d.centroid_ratio;
    vars.shortfall = d.shortfall_ratio;
    vars.noise_std = d.noise_std;
    vars.full_rub_score = d.full_rub_score;
    vars.analyses = i32::try_from(d.analyses).unwrap_or(i32::MAX);
    vars.rejected_samples = i32::try_from(det.rejected()).unwrap_or(i32::MAX);
    vars.bore_centre_x = d.bore.centre_x;
    vars.bore_centre_y = d.bore.centre_y;
    vars.bore_radius = d.bore.radius;
    vars.bore_quality = d.bore.quality;
    vars.bore_valid = d.bore.valid;
    vars.texture = d.texture;
    vars.envelope_share = d.envelope_share;
    vars.runout_amplitude = d.runout;
}

impl OrbitIdentifier {
    /// Index of the first grid sample at or after `t` (with a relative tolerance of 1e-9 of a
    /// sample period, so round-off in the master's clock does not drop or repeat a sample).
    fn first_index_at_or_after(&self, t: f64) -> u64 {
        let k = ((t - self.start_time) * self.sample_rate - 1e-9).ceil();
        if k > 0.0 { k as u64 } else { 0 }
    }

    /// Refuses a communication step that would push more than [`MAX_SAMPLES_PER_STEP`]
    /// samples: without it, an enormous step (say 1e300 s) would loop for ever.
    fn check_step_length(&self, time: f64, step: f64) -> Result<(), String> {
        let due =
            ((time + step - self.start_time) * self.sample_rate).ceil() - self.next_sample as f64;
        if due <= MAX_SAMPLES_PER_STEP {
            Ok(())
        } else {
            Err(format!(
                "communicationStepSize = {step:e} s spans {due:e} samples at sample_rate = {} Hz, \
                 more than the {MAX_SAMPLES_PER_STEP:e} samples one step may push; use shorter steps",
                self.sample_rate
            ))
        }
    }

    fn grid_time(&self, k: u64) -> f64 {
        self.start_time + k as f64 / self.sample_rate
    }

    /// Pushes grid samples up to (excluding) `until`, with the value `at(t_k)`.
    fn push_until(&mut self, until: f64, at: impl Fn(f64) -> (f64, f64), log: &mut dyn EventLog) {
        let end = self.first_index_at_or_after(until);
        while self.next_sample < end {
            let tk = self.grid_time(self.next_sample);
            let (x, y) = at(tk);
            let before = *self.detector.decision();
            self.detector.push(x, y);
            if log.enabled() {
                let after = self.detector.decision();
                if after.touchdown != before.touchdown {
                    log.event(format_args!("t = {tk:.6} s: touchdown {}", after.touchdown));
                }
                if after.class != before.class {
                    log.event(format_args!(
                        "t = {tk:.6} s: orbit class {} -> {} ({}), confidence {:.2}{}",
                        before.class.code(),
                        after.class.code(),
                        after.class,
                        after.confidence,
                        if after.early { ", short analyses" } else { "" }
                    ));
                }
            }
            self.next_sample += 1;
        }
    }
}

impl FmuModel for OrbitIdentifier {
    type Vars = Variables;

    fn info() -> &'static ModelInfo {
        &model_description::MODEL_INFO
    }

    fn initialize(vars: &mut Variables, env: &Environment) -> Result<Self, String> {
        let p = vars.parameters();
        let settings = settings_from(&p)?;
        let interpolation = interpolation_from(&p)?;
        let sample_rate = settings.sample_rate;
        let detector = Detector::new(settings).map_err(|e| format!("parameter {e}"))?;
        write_outputs(vars, detector.decision(), &detector);
        Ok(OrbitIdentifier {
            detector,
            interpolation,
            start_time: env.start_time,
            sample_rate,
            next_sample: 0,
            previous: None,
        })
    }

    /// A deserialized identifier must run with the settings and the resampling of the
    /// parameter variables (which the export layer has found inside their ranges): altered
    /// bytes could otherwise give the detector, say, a shortfall ratio of 0.
    fn check_restored(&self, vars: &Variables) -> Result<(), String> {
        let p = vars.parameters();
        if *self.detector.settings() != settings_from(&p)? {
            return Err("the detector's settings differ from the parameter variables".into());
        }
        if self.sample_rate != p.sample_rate || self.interpolation != interpolation_from(&p)? {
            return Err("the resampling differs from the parameter variables".into());
        }
        Ok(())
    }

    fn do_step(
        &mut self,
        vars: &mut Variables,
        time: f64,
        step: f64,
        log: &mut dyn EventLog,
    ) -> Result<StepOutcome, String> {
        self.check_step_length(time, step)?;
        let (x, y) = (vars.x, vars.y);
        match self.interpolation {
            Interpolation::Hold => self.push_until(time + step, |_| (x, y), log),
            Interpolation::Linear => {
                if let Some((tp, xp, yp)) = self.previous {
                    let span = time - tp;
                    self.push_until(
                        time,
                        |tk| {
                            let a = if span > 0.0 {
                                ((tk - tp) / span).clamp(0.0, 1.0)
                            } else {
                                1.0
                            };
                            (xp + a * (x - xp), yp + a * (y - yp))
                        },
                        log,
                    );
                }
                self.previous = Some((time, x, y));
            }
        }
        write_outputs(vars, self.detector.decision(), &self.detector);
        Ok(StepOutcome::Completed)
    }
}

fmu_export::export_fmu!(OrbitIdentifier);

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_export::Causality;

    /// The XML's start values give exactly the detector's physics-derived defaults, and every
    /// detector setting is an FMU parameter of the same name.
    #[test]
    fn xml_defaults_are_the_detector_defaults() {
        let vars = Variables::default();
        let derived = Settings::derived(vars.clearance, vars.sample_rate);
        assert_eq!(settings_from(&vars.parameters()).unwrap(), derived);
        let fields = serde_json::to_value(&derived).unwrap();
        for name in fields.as_object().unwrap().keys() {
            let v = model_description::MODEL_INFO
                .by_name(name)
                .unwrap_or_else(|| panic!("setting `{name}` is not in modelDescription.xml"));
            assert_eq!(v.causality, Causality::Parameter, "{name}");
        }
    }

    /// The XML's largest window and hop are the largest window the detector takes.
    #[test]
    fn xml_window_limits_are_the_detector_limits() {
        for name in ["window_len", "hop"] {
            let v = model_description::MODEL_INFO.by_name(name).unwrap();
            assert_eq!(v.max, Some(orbit_id::MAX_WINDOW as f64), "{name}");
        }
    }

    #[test]
    fn overrides_replace_derived_values() {
        let mut vars = Variables::default();
        vars.window_len = 2000;
        vars.pendulum_frequency = 20.0;
        vars.split_frequency = 55.0;
        let s = settings_from(&vars.parameters()).unwrap();
        assert_eq!(s.window_len, 2000);
        assert_eq!(s.hop, 2000 / 6);
        assert_eq!(s.pendulum_frequency, 20.0);
        assert_eq!(s.split_frequency, 55.0);
        vars.hop = 5000;
        let e = settings_from(&vars.parameters()).unwrap_err();
        assert!(e.contains("hop"), "{e}");
    }
}
