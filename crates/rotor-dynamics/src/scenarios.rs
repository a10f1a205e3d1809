//! The seven reference scenarios, loaded from the JSON files of the repository's
//! `scenarios/` folder (compiled in): `index.json` describes them, `<name>.json` holds the
//! flat parameter object (directly usable as fmpy `start_values`).
//!
//! Following the paper's protocol, two scenarios illustrate the method (pendulum vibration
//! and full rub on the reference machine) and five test its universality on other machines;
//! each response occurs at least twice, and `pendulum_to_full_rub_seizure` changes its
//! response during the run.

use orbit_class::OrbitClass;
use serde::Deserialize;

use crate::params::PlantParams;

const INDEX: &str = include_str!("../../../scenarios/index.json");
const FILES: [(&str, &str); 7] = [
    (
        "pendulum_reference.json",
        include_str!("../../../scenarios/pendulum_reference.json"),
    ),
    (
        "full_rub_seized_race.json",
        include_str!("../../../scenarios/full_rub_seized_race.json"),
    ),
    (
        "bouncing_unbalanced.json",
        include_str!("../../../scenarios/bouncing_unbalanced.json"),
    ),
    (
        "bouncing_soft_support.json",
        include_str!("../../../scenarios/bouncing_soft_support.json"),
    ),
    (
        "pendulum_heavy_rotor.json",
        include_str!("../../../scenarios/pendulum_heavy_rotor.json"),
    ),
    (
        "pendulum_to_full_rub_seizure.json",
        include_str!("../../../scenarios/pendulum_to_full_rub_seizure.json"),
    ),
    (
        "micro_bouncing.json",
        include_str!("../../../scenarios/micro_bouncing.json"),
    ),
];

/// A time span in which a response is expected in `orbit_truth`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExpectedSpan {
    /// Start \[s\].
    pub from: f64,
    /// End \[s\].
    pub to: f64,
    /// The response.
    pub response: OrbitClass,
}

/// One reference scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name, also the file stem.
    pub name: String,
    /// File name in `scenarios/`.
    pub file: String,
    /// `principle` (illustrates the method) or `universality`.
    pub purpose: String,
    /// What happens.
    pub description: String,
    /// Suggested stop time \[s\].
    pub stop_time: f64,
    /// Clearance the OrbitIdentifier must be given \[m\].
    pub identifier_clearance: f64,
    /// Expected responses with their spans.
    pub expected: Vec<ExpectedSpan>,
    /// The plant parameters.
    pub params: PlantParams,
}

#[derive(Deserialize)]
struct IndexFile {
    #[allow(dead_code)]
    about: String,
    scenarios: Vec<IndexEntry>,
}

#[derive(Deserialize)]
struct IndexEntry {
    name: String,
    file: String,
    purpose: String,
    description: String,
    stop_time: f64,
    identifier_clearance: f64,
    expected: Vec<IndexSpan>,
}

#[derive(Deserialize)]
struct IndexSpan {
    from: f64,
    to: f64,
    response: String,
    code: i32,
}

/// All seven scenarios, in index order.
///
/// # Panics
/// Only if the compiled-in JSON is malformed, which the crate's tests rule out.
pub fn all() -> Vec<Scenario> {
    let index: IndexFile = serde_json::from_str(INDEX).expect("scenarios/index.json is valid");
    index
        .scenarios
        .into_iter()
        .map(|e| {
            let text = FILES
                .iter()
                .find(|(f, _)| *f == e.file)
                .map(|(_, t)| *t)
                .unwrap_or_else(|| panic!("scenario file {} is not compiled in", e.file));
            let params: PlantParams = serde_json::from_str(text)
                .unwrap_or_else(|err| panic!("scenario file {}: {err}", e.file));
            let expected = e
                .expected
                .iter()
                .map(|s| {
                    let response = OrbitClass::from_code(s.code)
                        .unwrap_or_else(|| panic!("{}: bad response code {}", e.name, s.code));
                    assert_eq!(
                        response.name(),
                        s.response,
                        "{}: name/code mismatch",
                        e.name
                    );
                    ExpectedSpan {
                        from: s.from,
                        to: s.to,
                        response,
                    }
                })
                .collect();
            Scenario {
                name: e.name,
                file: e.file,
                purpose: e.purpose,
                description: e.description,
                stop_time: e.stop_time,
                identifier_clearance: e.identifier_clearance,
                expected,
                params,
            }
        })
        .collect()
}

/// The scenario with this name.
pub fn by_name(name: &str) -> Option<Scenario> {
    all().into_iter().find(|s| s.name == name)
}

/// The scenario names, in index order.
pub fn names() -> Vec<String> {
    all().into_iter().map(|s| s.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_is_consistent() {
        let all = all();
        assert_eq!(all.len(), 7);
        assert_eq!(all.iter().filter(|s| s.purpose == "principle").count(), 2);
        for s in &all {
            s.params.validate().unwrap();
            assert_eq!(s.file, format!("{}.json", s.name));
            assert_eq!(s.identifier_clearance, s.params.clearance, "{}", s.name);
            for e in &s.expected {
                assert!(e.from < e.to && e.to <= s.stop_time, "{}", s.name);
            }
        }
        for c in [
            OrbitClass::RubBouncing,
            OrbitClass::Pendulum,
            OrbitClass::FullRub,
        ] {
            let n = all
                .iter()
                .filter(|s| s.expected.iter().any(|e| e.response == c))
                .count();
            assert!(n >= 2, "{c} occurs in {n} scenarios");
        }
        assert!(all.iter().any(|s| {
            s.expected
                .windows(2)
                .any(|w| w[0].response != w[1].response)
        }));
        assert!(by_name("pendulum_reference").is_some());
        assert!(by_name("nope").is_none());
    }
}
