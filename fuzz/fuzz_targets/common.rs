//! What the fuzz targets share: the two FMUs behind one interface, and a byte reader.

#![allow(dead_code)]

#[cfg(not(any(feature = "orbit", feature = "rotor")))]
compile_error!("build the FMU targets with the feature orbit or rotor (fuzz/run does)");

use fmu_export::ModelInfo;
use fmu_export::harness::{Fmu, InstantiateArgs};

/// One of the two FMUs.
#[derive(Clone, Copy)]
pub struct Unit {
    pub api: fmu_export::Api,
    pub guid: &'static str,
    pub info: &'static ModelInfo,
    /// Largest communication step worth integrating in a fuzz run (longer steps are still
    /// tried, but only at sizes the FMU must refuse at once).
    pub long_step: f64,
}

#[cfg(all(feature = "orbit", feature = "rotor"))]
compile_error!("build the FMU targets with one of the features orbit, rotor (fuzz/run does)");

/// The FMU this build fuzzes (feature `orbit` or `rotor`).
#[cfg(feature = "orbit")]
pub const UNIT: Unit = Unit {
    api: orbit_identifier::fmi2::API,
    guid: orbit_identifier::model_description::GUID,
    info: &orbit_identifier::model_description::MODEL_INFO,
    long_step: 0.05,
};

#[cfg(feature = "rotor")]
pub const UNIT: Unit = Unit {
    api: rotor_tdb::fmi2::API,
    guid: rotor_tdb::model_description::GUID,
    info: &rotor_tdb::model_description::MODEL_INFO,
    long_step: 2e-3,
};

pub fn instantiate(unit: &Unit, logging: bool) -> Fmu {
    let mut args = InstantiateArgs::new("fuzz", unit.guid);
    args.logging_on = logging;
    Fmu::instantiate_with(unit.api, args).expect("instantiates")
}

/// Reads the fuzzer's bytes as a stream of small decisions; zeros once exhausted.
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { data }
    }
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn f64_raw(&mut self) -> f64 {
        let mut b = [0u8; 8];
        for x in &mut b {
            *x = self.u8();
        }
        f64::from_le_bytes(b)
    }
    pub fn rest(&mut self) -> &'a [u8] {
        core::mem::take(&mut self.data)
    }
    pub fn take(&mut self, n: usize) -> &'a [u8] {
        let n = n.min(self.data.len());
        let (head, tail) = self.data.split_at(n);
        self.data = tail;
        head
    }

    /// A value for a variable: mostly interesting ones (its range's ends and just outside,
    /// its start, zero, non-finite, huge), sometimes raw bits.
    pub fn value(&mut self, min: Option<f64>, max: Option<f64>) -> f64 {
        let lo = min.unwrap_or(-1.0);
        let hi = max.unwrap_or(1.0);
        match self.u8() % 16 {
            0 => lo,
            1 => hi,
            2 => lo - lo.abs().max(1e-300),
            3 => hi + hi.abs().max(1e-300),
            4 => 0.0,
            5 => f64::NAN,
            6 => f64::INFINITY,
            7 => f64::NEG_INFINITY,
            8 => 1e308,
            9 => -1e308,
            10 => f64::MIN_POSITIVE,
            11..=13 => {
                let a = f64::from(self.u8()) / 255.0;
                lo + a * (hi - lo)
            }
            _ => self.f64_raw(),
        }
    }

    /// A communication step: small ones mostly, bad ones sometimes.
    pub fn step(&mut self, long_step: f64) -> f64 {
        match self.u8() % 12 {
            0 => 0.0,
            1 => -1e-3,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => 1e300,
            5 => long_step,
            6 => {
                let h = self.f64_raw();
                // Raw steps only where they are cheap: tiny, or so long they must be refused.
                if h.abs() < long_step || h.abs() > 1e12 || !h.is_finite() { h } else { long_step }
            }
            k => long_step * f64::from(k) / 64.0,
        }
    }
}
