//! The strategy constructors `conventional`, `broyden`, `sysid` and `inverse` on an `Frf` (of
//! any channel count); `iterate` builds the strategy for the target's length from the handle.

use std::sync::Arc;

use rhai::{Engine, Map};

use super::call;
use super::identify::{cutoff, pseudo_inverse};
use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::options::Options;
use crate::script::types::{FrfHandle, NonlinearityHandle, StrategyHandle};
use crate::study::INVERSE_ESTIMATE_CUTOFF;
use runner_core::circulant_block::PseudoInverse;

/// `conventional` or `broyden`; the option is the pseudo-inverse's cutoff.
fn inverted(
    function: &'static str,
    f: FrfHandle,
    options: Map,
    make: fn(FrfHandle, PseudoInverse) -> StrategyHandle,
) -> Result<StrategyHandle> {
    let o = Options::new(function, options, &["cutoff"])?;
    Ok(make(f, pseudo_inverse(&o)?))
}

fn inverse(f: FrfHandle, options: Map) -> Result<StrategyHandle> {
    let o = Options::new("inverse", options, &["cutoff"])?;
    Ok(StrategyHandle::Inverse(f, cutoff(&o, INVERSE_ESTIMATE_CUTOFF)?))
}

/// Sysid of the FRF the nonlinearity was identified against: the same channels.
fn sysid(f: FrfHandle, nl: NonlinearityHandle) -> Result<StrategyHandle> {
    if f.inputs != nl.inputs || f.outputs != nl.outputs {
        return Err(Error::invalid(format!(
            "sysid: the nonlinearity is of drives {} and responses {}, the FRF of inputs {} and outputs {}",
            nl.inputs.join(", "),
            nl.outputs.join(", "),
            f.inputs.join(", "),
            f.outputs.join(", ")
        )));
    }
    Ok(StrategyHandle::Sysid(f, nl))
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<StrategyHandle>("Strategy");
    engine.register_fn("to_string", |s: &mut StrategyHandle| format!("Strategy({})", s.name()));
    let c = ctx.clone();
    engine.register_fn("conventional", move |f: FrfHandle| {
        call(&c, || inverted("conventional", f, Map::new(), StrategyHandle::Conventional))
    });
    let c = ctx.clone();
    engine.register_fn("conventional", move |f: FrfHandle, o: Map| {
        call(&c, || inverted("conventional", f, o, StrategyHandle::Conventional))
    });
    let c = ctx.clone();
    engine.register_fn("broyden", move |f: FrfHandle| {
        call(&c, || inverted("broyden", f, Map::new(), StrategyHandle::Broyden))
    });
    let c = ctx.clone();
    engine.register_fn("broyden", move |f: FrfHandle, o: Map| {
        call(&c, || inverted("broyden", f, o, StrategyHandle::Broyden))
    });
    let c = ctx.clone();
    engine.register_fn("inverse", move |f: FrfHandle| call(&c, || inverse(f, Map::new())));
    let c = ctx.clone();
    engine.register_fn("inverse", move |f: FrfHandle, o: Map| call(&c, || inverse(f, o)));
    let c = ctx.clone();
    engine.register_fn("sysid", move |f: FrfHandle, nl: NonlinearityHandle| call(&c, || sysid(f, nl)));
}
