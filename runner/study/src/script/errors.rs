//! Script errors as the user reads them: file, line and column, the source line and a caret.

use std::path::Path;

use rhai::{EvalAltResult, Position};

use super::limits::Limits;
use super::sandbox::{MAX_CALL_LEVELS, OPERATIONS_TOKEN};
use crate::error::Error;
use crate::nonlinearity::sandbox::located;

/// The innermost error of a chain through script functions, its message and position.
fn innermost(e: EvalAltResult, limits: &Limits) -> (String, Position) {
    match e {
        EvalAltResult::ErrorInFunctionCall(name, _, inner, _) => {
            let (m, p) = innermost(*inner, limits);
            (format!("in fn {name}: {m}"), p)
        }
        EvalAltResult::ErrorTooManyOperations(pos) => (
            format!(
                "stopped by the total operations limit: {} script operations in this script; runner run \
                 --max-total-operations N raises it (0 = no limit)",
                limits.total_operations
            ),
            pos,
        ),
        EvalAltResult::ErrorTerminated(token, pos) if token.to_string() == OPERATIONS_TOKEN => (
            format!(
                "stopped by the operations guard: {} script operations without an API call (an endless loop?); \
                 runner run --max-operations N raises the limit (0 = no limit)",
                limits.operations
            ),
            pos,
        ),
        // `on_progress` terminates with the signal on a stop request
        EvalAltResult::ErrorTerminated(token, pos) if token.is::<runner_core::stop::Signal>() => {
            (format!("interrupted by {}", token.cast::<runner_core::stop::Signal>()), pos)
        }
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

/// A runtime error located in `source` (the script at `origin`), a limit's message naming its
/// option.
pub fn runtime(origin: &Path, source: &str, e: EvalAltResult, limits: &Limits) -> Error {
    let (message, pos) = innermost(e, limits);
    located(origin, source, pos, &message)
}

/// A syntax error located in `source`.
pub fn syntax(origin: &Path, source: &str, e: &rhai::ParseError) -> Error {
    located(origin, source, e.position(), &format!("syntax error: {}", e.err_type()))
}
