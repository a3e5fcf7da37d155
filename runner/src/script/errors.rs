//! Script errors as the user reads them: file, line and column, the source line and a caret.

use std::path::Path;

use rhai::{EvalAltResult, Position};

use super::sandbox::{MAX_CALL_LEVELS, MAX_OPERATIONS, MAX_SCRIPT_TIME};
use crate::error::Error;
use crate::nonlinearity::sandbox::located;

/// The innermost error of a chain through script functions, its message and position.
fn innermost(e: EvalAltResult) -> (String, Position) {
    match e {
        EvalAltResult::ErrorInFunctionCall(name, _, inner, _) => {
            let (m, p) = innermost(*inner);
            (format!("in fn {name}: {m}"), p)
        }
        EvalAltResult::ErrorTooManyOperations(pos) => {
            (format!("stopped after {MAX_OPERATIONS} operations (an endless loop?)"), pos)
        }
        // `on_progress` terminates with the signal on a stop request, else for the wall clock.
        EvalAltResult::ErrorTerminated(token, pos) => match token.try_cast::<crate::stop::Signal>() {
            Some(signal) => (format!("interrupted by {signal}"), pos),
            None => (
                format!(
                    "stopped: the script computed for more than {} s without calling the API (an endless loop?)",
                    MAX_SCRIPT_TIME.as_secs_f64()
                ),
                pos,
            ),
        },
        EvalAltResult::ErrorStackOverflow(pos) => {
            (format!("too many nested function calls (at most {MAX_CALL_LEVELS})"), pos)
        }
        EvalAltResult::ErrorModuleNotFound(name, pos) => (
            format!(
                "cannot import '{name}': import is disabled in the sandbox; run a sibling script with run_script(\"name.rhai\")"
            ),
            pos,
        ),
        // A host function's error: its message is the runner error's text.
        EvalAltResult::ErrorRuntime(d, pos) => (d.to_string(), pos),
        mut other => {
            let pos = other.take_position();
            (other.to_string(), pos)
        }
    }
}

/// A runtime error located in `source` (the script at `origin`).
pub fn runtime(origin: &Path, source: &str, e: EvalAltResult) -> Error {
    let (message, pos) = innermost(e);
    located(origin, source, pos, &message)
}

/// A syntax error located in `source`.
pub fn syntax(origin: &Path, source: &str, e: &rhai::ParseError) -> Error {
    located(origin, source, e.position(), &format!("syntax error: {}", e.err_type()))
}
