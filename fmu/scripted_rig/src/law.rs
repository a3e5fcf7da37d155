//! The restoring law g(y) as a compiled rhai script, evaluated in a sandbox.
//!
//! Convention: the script defines `fn g(y)` returning the nonlinear restoring term in
//! displacement units (the rig adds k·g(y) to the linear spring force k·y). The plant's generic
//! parameters are visible inside `g` as the constants `p1`, `p2`, `p3`, `p4`.

use rhai::{AST, CallFnOptions, Dynamic, Engine, Position, Scope};

/// Name of the function the script must define.
pub const LAW_FN: &str = "g";
/// Names under which the plant's generic parameters are visible to the script.
pub const PARAM_NAMES: [&str; 4] = ["p1", "p2", "p3", "p4"];

/// A restoring law compiled once; each evaluation reuses the AST and the scope.
pub struct Law {
    engine: Engine,
    ast: AST,
    scope: Scope<'static>,
    origin: String,
    source: String,
}

/// Operations allowed for one evaluation of g; a restoring law needs a few dozen.
const MAX_OPERATIONS: u64 = 100_000;

/// An engine that can only compute: no `import`, no `eval`, no printing, and bounded work.
fn sandboxed_engine() -> Engine {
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

/// `origin:line:column: message`, then the source line and a caret under the column.
fn located(origin: &str, source: &str, pos: Position, message: &str) -> String {
    match (pos.line(), pos.position()) {
        (Some(line), col) => {
            let col = col.unwrap_or(1);
            let text = source.lines().nth(line - 1).unwrap_or("");
            format!("{origin}:{line}:{col}: {message}\n    {text}\n    {}^", " ".repeat(col.saturating_sub(1)))
        }
        _ => format!("{origin}: {message}"),
    }
}

/// A runtime error located in the script; rhai's own " (line l, position c)" suffix is dropped
/// because the location is printed in front.
fn runtime_error(origin: &str, source: &str, mut e: Box<rhai::EvalAltResult>) -> String {
    if matches!(*e, rhai::EvalAltResult::ErrorTooManyOperations(..)) {
        return format!("{origin}: `{LAW_FN}(y)` exceeded {MAX_OPERATIONS} operations (an endless loop?)");
    }
    let pos = e.position();
    e.clear_position();
    located(origin, source, pos, &e.to_string())
}

impl Law {
    /// Compiles `source` (named `origin` in messages) and checks that it defines `fn g(y)`.
    pub fn compile(source: &str, origin: &str) -> Result<Law, String> {
        let engine = sandboxed_engine();
        let ast = engine.compile(source).map_err(|e| {
            let pos = e.position();
            located(origin, source, pos, &e.err_type().to_string())
        })?;
        if !ast.iter_functions().any(|f| f.name == LAW_FN && f.params.len() == 1) {
            return Err(format!("{origin}: the restoring law must define `fn {LAW_FN}(y)`"));
        }
        let mut law = Law { engine, ast, scope: Scope::new(), origin: origin.to_owned(), source: source.to_owned() };
        law.set_parameters([0.0; 4]);
        Ok(law)
    }

    /// Makes the plant's parameter values visible to the script as constants `p1..p4`.
    pub fn set_parameters(&mut self, p: [f64; 4]) {
        self.scope.clear();
        for (name, value) in PARAM_NAMES.iter().zip(p) {
            self.scope.push_constant(*name, value);
        }
    }

    /// g(y). Integer results are accepted (a script may return `0`); anything else is an error.
    pub fn eval(&mut self, y: f64) -> Result<f64, String> {
        // eval_ast(false): the top level ran once at compile-check time; only `g` runs here.
        let options = CallFnOptions::new().eval_ast(false).rewind_scope(true);
        let r: Dynamic = self
            .engine
            .call_fn_with_options(options, &mut self.scope, &self.ast, LAW_FN, (y,))
            .map_err(|e| runtime_error(&self.origin, &self.source, e))?;
        if let Ok(v) = r.as_float() {
            Ok(v)
        } else if let Ok(i) = r.as_int() {
            Ok(i as f64)
        } else {
            Err(format!("{}: `{LAW_FN}(y)` must return a number, got {}", self.origin, r.type_name()))
        }
    }

    pub fn origin(&self) -> &str {
        &self.origin
    }
}

#[cfg(test)]
mod tests {
    use super::Law;

    #[test]
    fn parameters_are_visible_inside_g() {
        let mut law = Law::compile("fn g(y) { p1 * y + p4 * y * y * y }", "t.rhai").unwrap();
        law.set_parameters([2.0, 0.0, 0.0, 0.5]);
        assert_eq!(law.eval(2.0).unwrap(), 2.0 * 2.0 + 0.5 * 8.0);
    }

    #[test]
    fn integer_result_is_a_number() {
        let mut law = Law::compile("fn g(y) { 0 }", "t.rhai").unwrap();
        assert_eq!(law.eval(1.5).unwrap(), 0.0);
    }

    #[test]
    fn syntax_error_names_file_line_and_column() {
        let e = Law::compile("fn g(y) {\n  y * * 2\n}", "law.rhai").err().unwrap();
        assert!(e.starts_with("law.rhai:2:"), "{e}");
        assert!(e.contains("y * * 2") && e.contains('^'), "{e}");
    }

    #[test]
    fn missing_g_is_refused() {
        let e = Law::compile("fn h(y) { y }", "law.rhai").err().unwrap();
        assert!(e.contains("fn g(y)"), "{e}");
    }

    #[test]
    fn runtime_error_names_the_line() {
        let mut law = Law::compile("fn g(y) {\n  y + undefined_thing\n}", "law.rhai").unwrap();
        let e = law.eval(1.0).unwrap_err();
        assert!(e.starts_with("law.rhai:2:"), "{e}");
    }

    #[test]
    fn infinite_loop_is_stopped() {
        let mut law = Law::compile("fn g(y) { loop { y += 1.0; } }", "law.rhai").unwrap();
        let e = law.eval(1.0).unwrap_err();
        assert!(e.starts_with("law.rhai:") && e.contains("exceeded 100000 operations"), "{e}");
    }

    #[test]
    fn import_is_refused() {
        let mut law = Law::compile("fn g(y) { import \"x\" as m; y }", "law.rhai").unwrap();
        assert!(law.eval(1.0).is_err());
    }

    #[test]
    fn non_numeric_result_is_refused() {
        let mut law = Law::compile("fn g(y) { \"no\" }", "law.rhai").unwrap();
        assert!(law.eval(1.0).unwrap_err().contains("must return a number"));
    }
}
