//! Generates the export layer's own test model from `tests/test_model.xml`, with the same
//! generator the FMUs use.
fn main() {
    let xml = std::path::Path::new("tests/test_model.xml");
    println!("cargo:rerun-if-changed={}", xml.display());
    let categories = [
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logAll",
    ];
    let code = fmu_codegen::generate_from_file(xml, "::fmu_export", &categories)
        .unwrap_or_else(|e| panic!("{e}"));
    let out = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("test_model.rs");
    std::fs::write(out, code).unwrap();
}
