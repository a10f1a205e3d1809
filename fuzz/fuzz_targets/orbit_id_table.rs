//! The orbit-id CLI's rig-data file parser on arbitrary text, with arbitrary column choices.
//!
//! The parser lives in the binary (crates/orbit-id/src/bin/orbit-id/), not in the library, so
//! its two modules are compiled in here from their source files as they are. A library
//! function (say `orbit_id::table::read`) would let this target depend on it instead.
//! A finding is a panic, or an accepted table whose columns disagree in length or whose
//! line numbers do not increase.
#![no_main]

#[allow(dead_code)]
#[path = "../../crates/orbit-id/src/bin/orbit-id/args.rs"]
mod args;
#[allow(dead_code)]
#[path = "../../crates/orbit-id/src/bin/orbit-id/table.rs"]
mod table;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let (choice, text) = data.split_first().unwrap_or((&0, &[]));
    let Ok(text) = std::str::from_utf8(text) else {
        return;
    };
    let pick = |k: u8| {
        Some(match k % 10 {
            0 => args::Column::Index(1),
            1 => args::Column::Index(2),
            2 => args::Column::Index(3),
            3 => args::Column::Index(99),
            4 => args::Column::Name("t".into()),
            5 => args::Column::Name("x".into()),
            6 => args::Column::Name("y".into()),
            7 => args::Column::Name("time".into()),
            8 => args::Column::Name("X".into()),
            _ => return None,
        })
    };
    let (t, x, y) = match choice % 3 {
        0 => (None, None, None),
        1 => (pick(choice / 3), pick(choice / 5), pick(choice / 7)),
        _ => (pick(*choice), None, pick(choice.wrapping_mul(7))),
    };
    if let Ok(tab) = table::read(text, t.as_ref(), x.as_ref(), y.as_ref()) {
        assert_eq!(tab.t.len(), tab.x.len());
        assert_eq!(tab.t.len(), tab.y.len());
        assert_eq!(tab.t.len(), tab.lines.len());
        assert!(tab.lines.windows(2).all(|w| w[0] < w[1]));
        // What the CLI does next with an accepted table.
        let _ = table::Sampling::of(&tab);
    }
});
