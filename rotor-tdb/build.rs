//! Generates the variable table of the RotorTdb FMU from `modelDescription.xml`.
fn main() {
    fmu_codegen::build(&fmu_export::LOG_CATEGORIES);
}
