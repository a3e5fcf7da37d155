//! Reads `modelDescription.xml` out of a built plant library: the one FFI call of this tool.

use std::path::Path;

use anyhow::{Context, Result, bail};

pub fn model_description(lib_path: &Path) -> Result<String> {
    // SAFETY: the library is one of our own plant crates, just built; loading it runs no
    // initialisers beyond Rust's, and the symbol has the signature the exporter macro generates.
    unsafe {
        let lib = libloading::Library::new(lib_path).with_context(|| format!("loading {}", lib_path.display()))?;
        let f: libloading::Symbol<unsafe extern "C" fn() -> *const std::ffi::c_char> =
            lib.get(b"fmu_export_model_description\0").with_context(|| {
                format!(
                    "{} does not export fmu_export_model_description: is it built with fmu_export::export_fmu!?",
                    lib_path.display()
                )
            })?;
        let p = f();
        if p.is_null() {
            bail!(
                "{}: the plant's variable declaration is invalid (the exporter refused it; run its tests for the reason)",
                lib_path.display()
            );
        }
        Ok(std::ffi::CStr::from_ptr(p).to_str().context("model description is not UTF-8")?.to_owned())
    }
}
