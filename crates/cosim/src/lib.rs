//! A co-simulation master for the two touchdown FMUs, written against the `fmi` crate (the
//! import side of rust-fmi): it opens the packaged `.fmu` archives exactly as any other
//! importer would and couples RotorTdb's sensor outputs `x`, `y` to OrbitIdentifier's inputs.
//!
//! The coupling is the same as `scripts/cosim.py` (fmpy): a fixed communication step, Jacobi
//! order (the identifier is given the plant outputs at the start of each step, then both
//! step), so the two masters agree sample for sample.
#![forbid(unsafe_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::schema::fmi2::ScalarVariableElement;
use fmi::traits::FmiImport;

/// A value to give a variable before initialisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// A failure, with what was being done.
#[derive(Debug)]
pub struct Error(pub String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

fn err(what: impl std::fmt::Display) -> Error {
    Error(what.to_string())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Real,
    Integer,
    Boolean,
}

/// One instantiated FMU with its variables by name.
pub struct Unit {
    // Keeps the unpacked archive alive as long as the instance.
    _import: Fmi2Import,
    instance: InstanceCS,
    vars: HashMap<String, (u32, Kind)>,
    name: String,
}

impl Unit {
    /// Opens `fmu` and instantiates it for Co-Simulation.
    pub fn open(fmu: &Path, instance_name: &str) -> Result<Unit, Error> {
        let import: Fmi2Import = fmi::import::from_path(fmu)
            .map_err(|e| err(format!("cannot open {}: {e}", fmu.display())))?;
        let md = import.model_description();
        let name = md.model_name.clone();
        let mut vars = HashMap::new();
        for v in md.get_model_variables() {
            let kind = match v.elem {
                ScalarVariableElement::Real(_) => Kind::Real,
                ScalarVariableElement::Integer(_) => Kind::Integer,
                ScalarVariableElement::Boolean(_) => Kind::Boolean,
                _ => continue,
            };
            vars.insert(v.name.clone(), (v.value_reference, kind));
        }
        let instance = import
            .instantiate_cs(instance_name, false, false)
            .map_err(|e| err(format!("cannot instantiate {name}: {e}")))?;
        Ok(Unit {
            _import: import,
            instance,
            vars,
            name,
        })
    }

    fn var(&self, name: &str) -> Result<(u32, Kind), Error> {
        self.vars
            .get(name)
            .copied()
            .ok_or_else(|| err(format!("{} has no variable `{name}`", self.name)))
    }

    /// The value reference of a Real variable.
    pub fn real_ref(&self, name: &str) -> Result<u32, Error> {
        match self.var(name)? {
            (vr, Kind::Real) => Ok(vr),
            _ => Err(err(format!(
                "`{name}` of {} is not a Real variable",
                self.name
            ))),
        }
    }

    /// The value reference of an Integer variable.
    pub fn integer_ref(&self, name: &str) -> Result<u32, Error> {
        match self.var(name)? {
            (vr, Kind::Integer) => Ok(vr),
            _ => Err(err(format!(
                "`{name}` of {} is not an Integer variable",
                self.name
            ))),
        }
    }

    /// Sets a variable by name, converting the value to the variable's type.
    pub fn set(&mut self, name: &str, value: Value) -> Result<(), Error> {
        let (vr, kind) = self.var(name)?;
        let r = match (kind, value) {
            (Kind::Real, Value::Real(x)) => self.instance.set_real(&[vr], &[x]),
            (Kind::Real, Value::Integer(i)) => self.instance.set_real(&[vr], &[f64::from(i)]),
            (Kind::Integer, Value::Integer(i)) => self.instance.set_integer(&[vr], &[i]),
            (Kind::Integer, Value::Real(x)) if x.fract() == 0.0 && x.abs() < 2e9 => {
                self.instance.set_integer(&[vr], &[x as i32])
            }
            (Kind::Boolean, Value::Boolean(b)) => self.instance.set_boolean(&[vr], &[b as i32]),
            (k, v) => {
                return Err(err(format!(
                    "`{name}` of {} is {k:?}, the value {v:?} does not fit",
                    self.name
                )));
            }
        };
        r.map(|_| ())
            .map_err(|e| err(format!("setting `{name}` of {}: {e}", self.name)))
    }

    pub fn instance(&mut self) -> &mut InstanceCS {
        &mut self.instance
    }
}

/// Plant start values from a scenario JSON file (a flat object of parameter values).
pub fn read_start_values(path: &Path) -> Result<Vec<(String, Value)>, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
    let json: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| err(format!("{}: {e}", path.display())))?;
    let obj = json.as_object().ok_or_else(|| {
        err(format!(
            "{}: expected a JSON object of parameter values",
            path.display()
        ))
    })?;
    obj.iter()
        .map(|(k, v)| {
            let value = match v {
                serde_json::Value::Bool(b) => Value::Boolean(*b),
                serde_json::Value::Number(n) if n.is_i64() => {
                    Value::Integer(i32::try_from(n.as_i64().unwrap()).map_err(|_| {
                        err(format!("{}: `{k}` = {n} is out of range", path.display()))
                    })?)
                }
                serde_json::Value::Number(n) => Value::Real(n.as_f64().unwrap()),
                other => {
                    return Err(err(format!(
                        "{}: `{k}` = {other}, expected a number or a boolean",
                        path.display()
                    )));
                }
            };
            Ok((k.clone(), value))
        })
        .collect()
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Config {
    pub plant_fmu: PathBuf,
    pub identifier_fmu: PathBuf,
    pub plant_values: Vec<(String, Value)>,
    pub identifier_values: Vec<(String, Value)>,
    /// Clearance given to the identifier [m].
    pub clearance: f64,
    pub stop_time: f64,
    /// Communication step [s]; the identifier samples at its inverse.
    pub step: f64,
}

/// The coupled run, one entry per communication point (including t = 0).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub time: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub orbit_truth: Vec<i32>,
    pub orbit_class: Vec<i32>,
    pub mean_radius_ratio: Vec<f64>,
    pub dominant_frequency: Vec<f64>,
    pub whirl_frequency: Vec<f64>,
}

impl Trace {
    /// Share of points at or after `warmup` where `orbit_class` equals `orbit_truth`.
    pub fn agreement(&self, warmup: f64) -> f64 {
        let pairs: Vec<_> = self
            .time
            .iter()
            .zip(self.orbit_class.iter().zip(&self.orbit_truth))
            .filter(|(t, _)| **t >= warmup)
            .collect();
        if pairs.is_empty() {
            return f64::NAN;
        }
        pairs.iter().filter(|(_, (a, b))| a == b).count() as f64 / pairs.len() as f64
    }
}

/// Runs the coupled co-simulation.
pub fn run(cfg: &Config) -> Result<Trace, Error> {
    if !(cfg.step > 0.0 && cfg.stop_time > 0.0) {
        return Err(err(format!(
            "step = {} s and stop time = {} s must be positive",
            cfg.step, cfg.stop_time
        )));
    }
    let mut plant = Unit::open(&cfg.plant_fmu, "plant")?;
    let mut ident = Unit::open(&cfg.identifier_fmu, "identifier")?;
    let fail = |who: &str, what: &str, e: fmi::fmi2::Fmi2Error| err(format!("{who}: {what}: {e}"));
    for (u, who) in [(&mut plant, "RotorTdb"), (&mut ident, "OrbitIdentifier")] {
        u.instance()
            .setup_experiment(None, 0.0, Some(cfg.stop_time))
            .map_err(|e| fail(who, "fmi2SetupExperiment", e))?;
    }
    for (k, v) in &cfg.plant_values {
        plant.set(k, *v)?;
    }
    ident.set("clearance", Value::Real(cfg.clearance))?;
    ident.set("sample_rate", Value::Real(1.0 / cfg.step))?;
    for (k, v) in &cfg.identifier_values {
        ident.set(k, *v)?;
    }
    for (u, who) in [(&mut plant, "RotorTdb"), (&mut ident, "OrbitIdentifier")] {
        u.instance()
            .enter_initialization_mode()
            .map_err(|e| fail(who, "fmi2EnterInitializationMode", e))?;
        u.instance()
            .exit_initialization_mode()
            .map_err(|e| fail(who, "fmi2ExitInitializationMode", e))?;
    }
    let p_xy = [plant.real_ref("x")?, plant.real_ref("y")?];
    let p_truth = [plant.integer_ref("orbit_truth")?];
    let i_xy = [ident.real_ref("x")?, ident.real_ref("y")?];
    let i_class = [ident.integer_ref("orbit_class")?];
    let i_reals = [
        ident.real_ref("mean_radius_ratio")?,
        ident.real_ref("dominant_frequency")?,
        ident.real_ref("whirl_frequency")?,
    ];
    let n = (cfg.stop_time / cfg.step).round() as usize;
    let mut tr = Trace::default();
    let mut xy = [0.0; 2];
    let mut reals = [0.0; 3];
    let mut ints = [0; 1];
    let mut record =
        |plant: &mut Unit, ident: &mut Unit, t: f64, tr: &mut Trace| -> Result<(), Error> {
            plant
                .instance()
                .get_real(&p_xy, &mut xy)
                .map_err(|e| fail("RotorTdb", "fmi2GetReal", e))?;
            tr.time.push(t);
            tr.x.push(xy[0]);
            tr.y.push(xy[1]);
            plant
                .instance()
                .get_integer(&p_truth, &mut ints)
                .map_err(|e| fail("RotorTdb", "fmi2GetInteger", e))?;
            tr.orbit_truth.push(ints[0]);
            ident
                .instance()
                .get_integer(&i_class, &mut ints)
                .map_err(|e| fail("OrbitIdentifier", "fmi2GetInteger", e))?;
            tr.orbit_class.push(ints[0]);
            ident
                .instance()
                .get_real(&i_reals, &mut reals)
                .map_err(|e| fail("OrbitIdentifier", "fmi2GetReal", e))?;
            tr.mean_radius_ratio.push(reals[0]);
            tr.dominant_frequency.push(reals[1]);
            tr.whirl_frequency.push(reals[2]);
            Ok(())
        };
    record(&mut plant, &mut ident, 0.0, &mut tr)?;
    for k in 0..n {
        let t = k as f64 * cfg.step;
        let mut u = [0.0; 2];
        plant
            .instance()
            .get_real(&p_xy, &mut u)
            .map_err(|e| fail("RotorTdb", "fmi2GetReal", e))?;
        ident
            .instance()
            .set_real(&i_xy, &u)
            .map_err(|e| fail("OrbitIdentifier", "fmi2SetReal", e))?;
        plant
            .instance()
            .do_step(t, cfg.step, true)
            .map_err(|e| fail("RotorTdb", &format!("fmi2DoStep at t = {t}"), e))?;
        ident
            .instance()
            .do_step(t, cfg.step, true)
            .map_err(|e| fail("OrbitIdentifier", &format!("fmi2DoStep at t = {t}"), e))?;
        record(&mut plant, &mut ident, (k + 1) as f64 * cfg.step, &mut tr)?;
    }
    for (u, who) in [(&mut plant, "RotorTdb"), (&mut ident, "OrbitIdentifier")] {
        u.instance()
            .terminate()
            .map_err(|e| fail(who, "fmi2Terminate", e))?;
    }
    Ok(tr)
}
