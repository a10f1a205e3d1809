//! RotorTdb's parameter variables and the plant's parameters are one list: each parameter of
//! modelDescription.xml reaches the `PlantParams` field of its name, and nothing else changes.

use fmu_export::{Causality, VarType, VariableStore};
use rotor_tdb::model_description::{MODEL_INFO, Variables};
use rotor_tdb::plant_params;
use serde_json::{Map, Value};

/// The plant parameters of `vars`, by field name.
fn fields(vars: &Variables) -> Map<String, Value> {
    match serde_json::to_value(plant_params(&vars.parameters())).unwrap() {
        Value::Object(m) => m,
        other => panic!("PlantParams is not a struct: {other}"),
    }
}

#[test]
fn each_parameter_reaches_the_plant_field_of_its_name() {
    let defaults = fields(&Variables::default());
    let parameters: Vec<_> = MODEL_INFO
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .collect();
    let mut names: Vec<&str> = parameters.iter().map(|v| v.name).collect();
    let mut plant: Vec<&str> = defaults.keys().map(String::as_str).collect();
    names.sort_unstable();
    plant.sort_unstable();
    assert_eq!(names, plant, "the XML's parameters and the plant's fields");
    for v in parameters {
        // Another value inside the limits (for a Boolean, the other one).
        let mut vars = Variables::default();
        let r = v.value_reference;
        let set = match v.var_type {
            VarType::Real => {
                let (low, high) = v.limits().unwrap();
                let start = vars.get_real(r).unwrap();
                let x = if start < high {
                    start / 2.0 + high / 2.0
                } else {
                    low / 2.0 + start / 2.0
                };
                assert!(vars.set_real(r, x));
                Value::from(x)
            }
            VarType::Integer => {
                let (_, high) = v.limits().unwrap();
                let start = vars.get_integer(r).unwrap();
                let i = if f64::from(start) < high {
                    start + 1
                } else {
                    start - 1
                };
                assert!(vars.set_integer(r, i));
                Value::from(i)
            }
            VarType::Boolean => {
                let b = !vars.get_boolean(r).unwrap();
                assert!(vars.set_boolean(r, b));
                Value::from(b)
            }
            VarType::String => panic!("no String parameters"),
        };
        let mut expected = defaults.clone();
        expected.insert(v.name.to_owned(), set);
        assert_eq!(fields(&vars), expected, "{}", v.name);
    }
}
