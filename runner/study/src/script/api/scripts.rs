//! Script utilities: number formatting, `--set` values with defaults, and running sibling
//! scripts (`import` is disabled in the sandbox), one after another or side by side.

use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use rhai::{Array, Dynamic, Engine, NativeCallContext};

use super::{ScriptResult, call, script_error};
use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::run::run_in;

/// The sibling script `name` (a plain `.rhai` file name), refused when it is already running.
fn sibling(ctx: &Context, function: &str, name: &str) -> Result<PathBuf> {
    let p = Path::new(name);
    let plain = matches!(p.components().collect::<Vec<_>>()[..], [Component::Normal(_)]) && name.ends_with(".rhai");
    if !plain {
        return Err(Error::invalid(format!(
            "{function}: '{name}' must name a .rhai script in {} (no directories, no '..')",
            ctx.script_dir.display()
        )));
    }
    let path = ctx.script_path(name)?;
    if ctx.stack.lock().expect("not poisoned").contains(&path) {
        return Err(Error::invalid(format!("{function}: {} is already running (recursion)", path.display())));
    }
    Ok(path)
}

fn failed(function: &str, name: &str, e: Error) -> Box<rhai::EvalAltResult> {
    Box::new(rhai::EvalAltResult::ErrorRuntime(
        format!("{function}(\"{name}\") failed:\n{e}").into(),
        rhai::Position::NONE,
    ))
}

fn run_script(ncx: &NativeCallContext, ctx: &Arc<Context>, name: &str) -> ScriptResult<Dynamic> {
    let path = sibling(ctx, "run_script", name).map_err(script_error)?;
    let r = run_in(ncx.engine(), ctx, &path).map_err(|e| failed("run_script", name, e));
    ctx.api_returned();
    r
}

/// Runs the sibling scripts `names` side by side (`--jobs` at once, each on an engine of its
/// own) and returns their values in order. What they print and add to the report comes out in
/// list order after they have all ended, as if run one after another; their files are the same
/// as long as each writes its own (default iteration directories are numbered per script). The
/// first failure in list order is the error, after the output of the scripts before it.
fn run_scripts(ctx: &Arc<Context>, names: Array) -> ScriptResult<Array> {
    let names: Vec<String> = names
        .into_iter()
        .map(|n| {
            n.into_string()
                .map_err(|t| script_error(Error::invalid(format!("run_scripts: names are strings, got {t}"))))
        })
        .collect::<ScriptResult<_>>()?;
    let paths: Vec<PathBuf> =
        names.iter().map(|n| sibling(ctx, "run_scripts", n)).collect::<Result<_>>().map_err(script_error)?;
    let children: Vec<Arc<Context>> = paths.iter().map(|p| Arc::new(ctx.child(p))).collect();
    let results: Vec<Mutex<Option<Result<Dynamic>>>> = paths.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..ctx.jobs.min(paths.len()) {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(path) = paths.get(i) else { break };
                    let child = &children[i];
                    let result = run_in(&crate::script::engine_for(child), child, path);
                    *results[i].lock().expect("not poisoned") = Some(result);
                }
            });
        }
    });
    ctx.api_returned();
    let mut values = Array::new();
    for ((name, child), result) in names.iter().zip(children).zip(results) {
        let child = Arc::into_inner(child).expect("the workers have ended");
        ctx.absorb(child);
        match result.into_inner().expect("not poisoned").expect("every script ran") {
            Ok(value) => values.push(value),
            Err(e) => return Err(failed("run_scripts", name, e)),
        }
    }
    Ok(values)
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
    engine.register_fn("run_scripts", move |names: Array| run_scripts(&c, names));
    let c = ctx.clone();
    engine.register_fn("out_dir", move || call(&c, || Ok(c.out_dir.display().to_string())));
}
