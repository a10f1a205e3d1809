//! Generates the test model's variable table from `modelDescription.xml`, as the FMUs do.
fn main() {
    fmu_codegen::build(&fmu_export::LOG_CATEGORIES);
}
