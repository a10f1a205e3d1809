//! Generates the variable table of the OrbitIdentifier FMU from `modelDescription.xml`;
//! on macOS, names the dylib after its model identifier.
fn main() {
    fmu_codegen::build(&fmu_export::LOG_CATEGORIES);
    fmu_codegen::apple_install_name();
}
