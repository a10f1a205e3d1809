//! What an FMU's variables are. The tables are generated from `modelDescription.xml` by
//! `fmu-codegen`, so the code and the XML cannot drift apart.

use core::fmt;

/// The base type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub const fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// `causality` of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    pub const fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// `variability` of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub const fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// One scalar variable as declared in `modelDescription.xml`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariableInfo {
    pub name: &'static str,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// Unit of a Real variable (as declared in `<UnitDefinitions>`), if any.
    pub unit: Option<&'static str>,
    /// Smallest allowed value (Real and Integer), if declared.
    pub min: Option<f64>,
    /// Largest allowed value (Real and Integer), if declared.
    pub max: Option<f64>,
    pub description: &'static str,
}

impl VariableInfo {
    /// Whether `fmi2Set*` may write this variable at all (in some state).
    pub const fn is_settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
            && !matches!(self.variability, Variability::Constant)
    }

    /// A value set for this variable, checked against the declared range.
    pub fn check_range(&self, value: f64) -> Result<(), RangeError> {
        if value.is_nan() || value.is_infinite() {
            return Err(RangeError::NotFinite);
        }
        if let Some(min) = self.min
            && value < min
        {
            return Err(RangeError::BelowMin(min));
        }
        if let Some(max) = self.max
            && value > max
        {
            return Err(RangeError::AboveMax(max));
        }
        Ok(())
    }
}

/// Why a value is outside what a variable accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RangeError {
    NotFinite,
    BelowMin(f64),
    AboveMax(f64),
}

impl fmt::Display for RangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RangeError::NotFinite => f.write_str("expected a finite number"),
            RangeError::BelowMin(m) => write!(f, "expected at least {}", Number(*m)),
            RangeError::AboveMax(m) => write!(f, "expected at most {}", Number(*m)),
        }
    }
}

/// A number as people write it: plain between 1e-3 and 1e6, in exponent form outside.
#[derive(Debug, Clone, Copy)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-3..1e6).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Identity and variables of one FMU, generated from its `modelDescription.xml`.
#[derive(Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub guid: &'static str,
    pub version: &'static str,
    pub log_categories: &'static [&'static str],
    /// All scalar variables, sorted by (type, value reference) so look-ups can bisect.
    pub variables: &'static [VariableInfo],
}

impl ModelInfo {
    /// The variable of type `ty` with value reference `vr`.
    pub fn variable(&self, ty: VarType, vr: u32) -> Option<&'static VariableInfo> {
        let key = (ty as u8, vr);
        self.variables
            .binary_search_by_key(&key, |v| (v.var_type as u8, v.value_reference))
            .ok()
            .map(|i| &self.variables[i])
    }

    /// Any variable with value reference `vr`, whatever its type (for error messages).
    pub fn any_variable(&self, vr: u32) -> Option<&'static VariableInfo> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&'static VariableInfo> {
        self.variables.iter().find(|v| v.name == name)
    }
}

/// Storage of every variable's current value: a plain struct generated from the XML, one field
/// per variable, whose `Default` holds the start values.
pub trait VariableStore: Clone + Default + Send + 'static {
    fn get_real(&self, vr: u32) -> Option<f64>;
    fn set_real(&mut self, vr: u32, value: f64) -> bool;
    fn get_integer(&self, vr: u32) -> Option<i32>;
    fn set_integer(&mut self, vr: u32, value: i32) -> bool;
    fn get_boolean(&self, vr: u32) -> Option<bool>;
    fn set_boolean(&mut self, vr: u32, value: bool) -> bool;
    fn get_string(&self, vr: u32) -> Option<&str>;
    fn set_string(&mut self, vr: u32, value: &str) -> bool;
}
