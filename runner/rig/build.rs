//! Compiles the C logger shim: FMI's logger callback is variadic, which Rust cannot define.

fn main() {
    println!("cargo:rerun-if-changed=src/fmu/logger.c");
    cc::Build::new().file("src/fmu/logger.c").warnings(true).compile("runner_fmu_logger");
}
