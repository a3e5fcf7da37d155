//! Logging through the importer's callback (FMI 2.0's variadic `logger` or FMI 3.0's
//! `logMessage`), honouring `fmi2SetDebugLogging`/`fmi3SetDebugLogging`.

use std::ffi::CString;

use crate::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use crate::version::Status;
use fmi3_types::{Fmi3InstanceEnvironment, Fmi3LogMessageCallback, Fmi3Status};

/// Where messages go: the FMI 2.0 callback struct, or FMI 3.0's callback and environment.
#[derive(Clone, Copy)]
pub enum Callback {
    Fmi2(Fmi2CallbackFunctions),
    Fmi3 { log_message: Option<Fmi3LogMessageCallback>, environment: Fmi3InstanceEnvironment },
}

/// Categories every exported FMU declares, before the plant's own.
pub const STANDARD_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Warnings: the call succeeded with a caveat"),
    ("logStatusError", "Errors: illegal calls, unknown value references, failed steps"),
    ("logCalls", "Every FMI call (debug)"),
];

/// A log category, as its position in the declared list (the standard ones first).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Category(usize);

impl Category {
    pub const STATUS_WARNING: Category = Category(0);
    pub const STATUS_ERROR: Category = Category(1);
    pub const CALLS: Category = Category(2);
}

/// The importer's callbacks plus which categories are switched on, resolved to flags when
/// logging is configured (instantiation and `fmi2SetDebugLogging`), so that a call never
/// compares category names.
pub struct Logger {
    callbacks: Callback,
    instance_name: CString,
    categories: Vec<&'static str>,
    /// The same names as C strings, made once for the callback.
    categories_c: Vec<CString>,
    enabled: Vec<bool>,
    /// `enabled[Category::CALLS]`, read on every FMI call.
    calls: bool,
}

impl Logger {
    /// Warnings and errors are on by default; `logCalls` follows `loggingOn`.
    pub fn new(
        callbacks: Callback,
        instance_name: &str,
        plant_categories: &[(&'static str, &'static str)],
        logging_on: bool,
    ) -> Logger {
        let categories: Vec<&'static str> =
            STANDARD_CATEGORIES.iter().chain(plant_categories).map(|(n, _)| *n).collect();
        let categories_c = categories.iter().map(|c| c_string(c)).collect();
        let enabled = (0..categories.len()).map(|i| i != Category::CALLS.0 || logging_on).collect();
        Logger {
            callbacks,
            instance_name: c_string(instance_name),
            categories,
            categories_c,
            enabled,
            calls: logging_on,
        }
    }

    /// `fmi2SetDebugLogging`: no categories means all of them.
    pub fn set(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        let result = self.set_flags(on, categories);
        self.calls = self.enabled[Category::CALLS.0];
        result
    }

    fn set_flags(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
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

    /// Whether every FMI call is to be logged (`logCalls`): a flag, no lookup.
    #[inline]
    pub fn calls_enabled(&self) -> bool {
        self.calls
    }

    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled.get(category.0).copied().unwrap_or(false)
    }

    /// Logs `message` if its category is on, with the status in the callback's own type.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let message = c_string(message);
        let category = self.categories_c[category.0].as_ptr();
        match self.callbacks {
            Callback::Fmi2(callbacks) => {
                let Some(logger) = callbacks.logger else { return };
                // SAFETY: the importer supplied this callback for exactly this use; every string
                // argument is a valid NUL-terminated C string that outlives the call, and the
                // format is "%s".
                unsafe {
                    logger(
                        callbacks.component_environment,
                        self.instance_name.as_ptr(),
                        Fmi2Status(status as i32),
                        category,
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    )
                }
            }
            Callback::Fmi3 { log_message, environment } => {
                let Some(log_message) = log_message else { return };
                // SAFETY: as above; FMI 3.0's callback takes the message already formatted.
                unsafe { log_message(environment, Fmi3Status(status as i32), category, message.as_ptr()) }
            }
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::STATUS_ERROR, message);
    }
}

/// A C string from arbitrary text; interior NULs become spaces rather than truncating the text.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("NULs were replaced")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn category_constants_are_the_standard_positions() {
        let at = |c: Category| STANDARD_CATEGORIES[c.0].0;
        assert_eq!(at(Category::STATUS_WARNING), "logStatusWarning");
        assert_eq!(at(Category::STATUS_ERROR), "logStatusError");
        assert_eq!(at(Category::CALLS), "logCalls");
    }

    #[test]
    fn the_calls_flag_follows_logging_on_and_set_debug_logging() {
        let callbacks = Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        let mut l = Logger::new(Callback::Fmi2(callbacks), "i", &[("logPhysics", "")], false);
        assert!(!l.calls_enabled() && l.is_enabled(Category::STATUS_ERROR));
        l.set(true, &["logCalls".into()]).unwrap();
        assert!(l.calls_enabled());
        l.set(false, &[]).unwrap();
        assert!(!l.calls_enabled() && !l.is_enabled(Category::STATUS_WARNING));
        // an unknown name is refused; the names before it are applied, as before
        assert!(l.set(true, &["logCalls".into(), "nope".into()]).unwrap_err().contains("unknown log category 'nope'"));
        assert!(l.calls_enabled());
        assert!(!l.is_enabled(Category(4)));
    }
}
