//! The rhai engine nonlinearity models run in, and script errors located in their source.

use std::path::Path;

use rhai::{Engine, EvalAltResult, Position};

use crate::error::Error;

/// Operations allowed for one evaluation of a model function (one sample). A model function is a
/// few dozen operations; an infinite loop hits this bound within milliseconds.
pub const MAX_OPERATIONS: u64 = 100_000;

/// An engine that can only compute: no `import` (so no file access: rhai's core has no file
/// API), no `eval`, no printing, and bounded operations, call depth and container sizes.
pub fn engine() -> Engine {
    let mut engine = Engine::new();
    engine.set_module_resolver(rhai::module_resolvers::DummyModuleResolver::new());
    engine.disable_symbol("eval");
    engine.on_print(|_| {});
    engine.on_debug(|_, _, _| {});
    engine.set_max_operations(MAX_OPERATIONS);
    engine.set_max_call_levels(32);
    engine.set_max_expr_depths(64, 32);
    engine.set_max_string_size(10_000);
    engine.set_max_array_size(10_000);
    engine.set_max_map_size(1_000);
    engine
}

/// A script error at `pos` in `source`: file, line and column, then the source line and a caret.
pub fn located(origin: &Path, source: &str, pos: Position, message: &str) -> Error {
    let (line, column) = (pos.line(), pos.position());
    let message = match line {
        Some(l) => {
            let col = column.unwrap_or(1);
            let text = source.lines().nth(l - 1).unwrap_or("");
            format!("{message}\n    {text}\n    {}^", " ".repeat(col.saturating_sub(1)))
        }
        None => message.to_owned(),
    };
    Error::Config { path: origin.to_path_buf(), line, column: line.and(column), message }
}

/// A runtime error, located; rhai's own "(line l, position c)" suffix is dropped for the prefix.
pub fn runtime(origin: &Path, source: &str, mut e: Box<EvalAltResult>, context: &str) -> Error {
    if matches!(*e, EvalAltResult::ErrorTooManyOperations(..)) {
        let message = format!("{context}: exceeded {MAX_OPERATIONS} operations for one sample (an endless loop?)");
        return Error::Config { path: origin.to_path_buf(), line: None, column: None, message };
    }
    let pos = e.position();
    e.clear_position();
    located(origin, source, pos, &format!("{context}: {e}"))
}

/// A compile (syntax) error, located.
pub fn syntax(origin: &Path, source: &str, e: &rhai::ParseError) -> Error {
    located(origin, source, e.position(), &format!("syntax error: {}", e.err_type()))
}
