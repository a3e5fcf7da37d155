//! The strategy constructors: `conventional`, `broyden`, `sysid` on a one-channel `Frf` and on
//! an `FrfMatrix`, and `inverse` on an `FrfMatrix`; `iterate` builds the strategy for the
//! target's length from the handle.

use std::sync::Arc;

use rhai::{Engine, Map};

use super::call;
use super::identify_mimo::{cutoff, pseudo_inverse};
use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::options::Options;
use crate::script::types::{
    FrfHandle, FrfMatrixHandle, MimoNonlinearityHandle, MimoStrategyHandle, NonlinearityHandle, StrategyHandle,
};
use crate::study::INVERSE_ESTIMATE_CUTOFF;
use runner_core::circulant_block::PseudoInverse;

/// `conventional` or `broyden` on an FRF matrix; the option is the pseudo-inverse's cutoff.
fn inverted(
    function: &'static str,
    f: FrfMatrixHandle,
    options: Map,
    make: fn(FrfMatrixHandle, PseudoInverse) -> MimoStrategyHandle,
) -> Result<StrategyHandle> {
    let o = Options::new(function, options, &["cutoff"])?;
    Ok(StrategyHandle::Mimo(make(f, pseudo_inverse(&o)?)))
}

fn inverse(f: FrfMatrixHandle, options: Map) -> Result<StrategyHandle> {
    let o = Options::new("inverse", options, &["cutoff"])?;
    Ok(StrategyHandle::Mimo(MimoStrategyHandle::Inverse(f, cutoff(&o, INVERSE_ESTIMATE_CUTOFF)?)))
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<StrategyHandle>("Strategy");
    engine.register_fn("conventional", |f: FrfHandle| StrategyHandle::Conventional(f));
    engine.register_fn("broyden", |f: FrfHandle| StrategyHandle::Broyden(f));
    engine.register_fn("sysid", |f: FrfHandle, nl: NonlinearityHandle| StrategyHandle::Sysid(f, nl));
    engine.register_fn("to_string", |s: &mut StrategyHandle| format!("Strategy({})", s.name()));
    let c = ctx.clone();
    engine.register_fn("conventional", move |f: FrfMatrixHandle| {
        call(&c, || inverted("conventional", f, Map::new(), MimoStrategyHandle::Conventional))
    });
    let c = ctx.clone();
    engine.register_fn("conventional", move |f: FrfMatrixHandle, o: Map| {
        call(&c, || inverted("conventional", f, o, MimoStrategyHandle::Conventional))
    });
    let c = ctx.clone();
    engine.register_fn("broyden", move |f: FrfMatrixHandle| {
        call(&c, || inverted("broyden", f, Map::new(), MimoStrategyHandle::Broyden))
    });
    let c = ctx.clone();
    engine.register_fn("broyden", move |f: FrfMatrixHandle, o: Map| {
        call(&c, || inverted("broyden", f, o, MimoStrategyHandle::Broyden))
    });
    let c = ctx.clone();
    engine.register_fn("inverse", move |f: FrfMatrixHandle| call(&c, || inverse(f, Map::new())));
    let c = ctx.clone();
    engine.register_fn("inverse", move |f: FrfMatrixHandle, o: Map| call(&c, || inverse(f, o)));
    engine.register_fn("sysid", |f: FrfMatrixHandle, nl: MimoNonlinearityHandle| {
        StrategyHandle::Mimo(MimoStrategyHandle::Sysid(f, nl))
    });
    // On one channel: 1/H2 of the measured spectra.
    engine.register_fn("inverse", |f: FrfHandle| StrategyHandle::Inverse(f));
    // Mixed one-channel and matrix arguments: errors that say which is which.
    let c = ctx.clone();
    engine.register_fn("sysid", move |_: FrfHandle, _: MimoNonlinearityHandle| {
        call(&c, || -> Result<StrategyHandle> {
            Err(Error::invalid(
                "sysid: a MimoNonlinearity goes with the FrfMatrix it was identified against, not an Frf",
            ))
        })
    });
    let c = ctx.clone();
    engine.register_fn("sysid", move |_: FrfMatrixHandle, _: NonlinearityHandle| {
        call(&c, || -> Result<StrategyHandle> {
            Err(Error::invalid(
                "sysid: an FrfMatrix needs the MimoNonlinearity from identify(rig, frf_matrix, drive_map, options)",
            ))
        })
    });
}
