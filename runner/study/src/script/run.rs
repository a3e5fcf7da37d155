//! Compiling and running one script file with the settings as constants.

use std::path::Path;
use std::sync::Arc;

use rhai::{Dynamic, Engine, Scope};

use super::context::Context;
use super::errors;
use crate::error::{Error, Result};

/// Runs the script at `path` on `engine`; its settings become constants. Nested calls (from
/// `run_script`) share the context.
pub fn run_in(engine: &Engine, ctx: &Arc<Context>, path: &Path) -> Result<Dynamic> {
    let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let ast = engine.compile(&source).map_err(|e| errors::syntax(path, &source, &e))?;
    let mut scope = Scope::new();
    for (k, v) in &ctx.settings {
        scope.push_constant_dynamic(k.clone(), v.clone());
    }
    ctx.stack.lock().expect("not poisoned").push(path.to_path_buf());
    ctx.api_returned();
    let result = engine.eval_ast_with_scope::<Dynamic>(&mut scope, &ast);
    ctx.stack.lock().expect("not poisoned").pop();
    result.map_err(|e| errors::runtime(path, &source, *e, &ctx.limits))
}
