//! Logging through the importer's callback, honouring `fmi2SetDebugLogging`.

use std::ffi::CString;

use crate::ffi::{FMI2_ERROR, Fmi2CallbackFunctions, Fmi2Status};

/// Categories every exported FMU declares, before the plant's own.
pub const STANDARD_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Warnings: the call succeeded with a caveat"),
    ("logStatusError", "Errors: illegal calls, unknown value references, failed steps"),
    ("logCalls", "Every FMI call (debug)"),
];

/// The importer's callbacks plus which categories are switched on.
pub struct Logger {
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    categories: Vec<&'static str>,
    enabled: Vec<bool>,
}

impl Logger {
    /// Warnings and errors are on by default; `logCalls` follows `loggingOn`.
    pub fn new(
        callbacks: Fmi2CallbackFunctions,
        instance_name: &str,
        plant_categories: &[(&'static str, &'static str)],
        logging_on: bool,
    ) -> Logger {
        let categories: Vec<&'static str> =
            STANDARD_CATEGORIES.iter().chain(plant_categories).map(|(n, _)| *n).collect();
        let enabled = categories.iter().map(|c| *c != "logCalls" || logging_on).collect();
        Logger { callbacks, instance_name: c_string(instance_name), categories, enabled }
    }

    /// `fmi2SetDebugLogging`: no categories means all of them.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Ok(());
        }
        for name in categories {
            let i =
                self.categories.iter().position(|c| c == name).ok_or_else(|| {
                    format!("unknown log category '{name}' (declared: {})", self.categories.join(", "))
                })?;
            self.enabled[i] = on;
        }
        Ok(())
    }

    pub fn is_enabled(&self, category: &str) -> bool {
        self.categories.iter().zip(&self.enabled).any(|(c, on)| *c == category && *on)
    }

    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(logger) = self.callbacks.logger else { return };
        let category = c_string(category);
        let message = c_string(message);
        // SAFETY: the importer supplied this callback for exactly this use; every string argument
        // is a valid NUL-terminated C string that outlives the call, and the format is "%s".
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }

    pub fn error(&self, message: &str) {
        self.log(FMI2_ERROR, "logStatusError", message);
    }
}

/// A C string from arbitrary text; interior NULs become spaces rather than truncating the text.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("NULs were replaced")
}
