//! Script utilities: number formatting, `--set` values with defaults, and running sibling
//! scripts (`import` is disabled in the sandbox).

use std::path::{Component, Path};
use std::sync::Arc;

use rhai::{Dynamic, Engine, NativeCallContext};

use super::{ScriptResult, call, script_error};
use crate::error::Error;
use crate::script::context::Context;
use crate::script::run::run_in;

fn run_script(ncx: &NativeCallContext, ctx: &Arc<Context>, name: &str) -> ScriptResult<Dynamic> {
    let p = Path::new(name);
    let plain = matches!(p.components().collect::<Vec<_>>()[..], [Component::Normal(_)]) && name.ends_with(".rhai");
    if !plain {
        let e = Error::invalid(format!(
            "run_script: '{name}' must name a .rhai script in {} (no directories, no '..')",
            ctx.script_dir.display()
        ));
        return Err(script_error(e));
    }
    let path = ctx.script_path(name).map_err(script_error)?;
    if ctx.stack.lock().expect("not poisoned").contains(&path) {
        return Err(script_error(Error::invalid(format!(
            "run_script: {} is already running (recursion)",
            path.display()
        ))));
    }
    let r = run_in(ncx.engine(), ctx, &path).map_err(|e| {
        Box::new(rhai::EvalAltResult::ErrorRuntime(
            format!("run_script(\"{name}\") failed:\n{e}").into(),
            rhai::Position::NONE,
        ))
    });
    ctx.api_returned();
    r
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_fn("fmt", |x: f64, decimals: i64| format!("{x:.*}", decimals.clamp(0, 17) as usize));
    engine.register_fn("fmt", |x: i64, _decimals: i64| x.to_string());
    let c = ctx.clone();
    engine.register_fn("setting", move |key: &str, default: Dynamic| {
        c.settings.iter().find(|(k, _)| k == key).map_or(default, |(_, v)| v.clone())
    });
    let c = ctx.clone();
    engine.register_fn("run_script", move |ncx: NativeCallContext, name: &str| run_script(&ncx, &c, name));
    let c = ctx.clone();
    engine.register_fn("out_dir", move || call(&c, || Ok(c.out_dir.display().to_string())));
}
