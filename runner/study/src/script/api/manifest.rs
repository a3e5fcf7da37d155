//! The study manifest of a script's `iterate`: the same [`study_manifest`] as the CLI's, with
//! the strategy's settings taken from what it is built from. A script hands `iterate` fitted
//! objects, not the options that made them, so the FRF fits and identified nonlinearities enter
//! as fingerprints of their numbers: a resume with another FRF or q is refused.

use super::iterate::Setup;
use crate::error::Result;
use crate::script::options::Options;
use crate::script::types::{Q, RigHandle, StrategyHandle};
use crate::study::{Settings, StudyInputs, debug_sha256, study_manifest};
use runner_core::circulant_block::PseudoInverse;

/// What the strategy of `handle` is built from.
fn settings(handle: &StrategyHandle) -> Settings {
    let mut s = Settings::default();
    s.set("frf_frames", handle.frf().raw.frames);
    let pseudo_inverse = |s: &mut Settings, p: &PseudoInverse| {
        s.set(
            "pseudo_inverse",
            format!("cutoff {} σ_max, warn above condition {}", p.relative_cutoff, p.warn_condition),
        );
    };
    match handle {
        StrategyHandle::Conventional(f, p) | StrategyHandle::Broyden(f, p) => {
            s.set("frf_model", debug_sha256(&*f.model));
            pseudo_inverse(&mut s, p);
        }
        StrategyHandle::Sysid(f, nl) => {
            // Sysid models the plant without the hold: C̃ comes from the unheld fit.
            s.set("frf_model_without_hold", debug_sha256(&*f.unheld)).set("hold_modelled", format!("{:?}", f.hold));
            pseudo_inverse(&mut s, &nl.pseudo_inverse);
            let q = match &nl.q {
                Q::Static(q) => format!("static polynomials, sha256 {}", debug_sha256(&**q)),
                Q::Transformed(q) => {
                    format!("transformed coordinates, sha256 {}", debug_sha256(&(&q.structure, &q.curves, &q.offset)))
                }
                Q::PerChannel(q) => {
                    let laws: Vec<String> =
                        q.laws.iter().map(|m| format!("{} {:?}", m.model.origin().display(), m.theta)).collect();
                    format!("rhai models per channel: {}", laws.join("; "))
                }
            };
            s.set("nonlinearity", q);
        }
        // G = Sxy Syy⁺ uses the measured bins, not a fit.
        StrategyHandle::Inverse(f, cutoff) => {
            s.set("frf_measured", debug_sha256(&*f.raw)).set("inverse_cutoff", *cutoff);
        }
    }
    s
}

/// Writes the manifest into the iteration's directory, or on resume checks it first.
pub(super) fn begin(
    o: &Options,
    rig: &RigHandle,
    target: &[Vec<f64>],
    strategy: &StrategyHandle,
    setup: &Setup,
) -> Result<()> {
    let manifest = {
        let system = rig.system.lock().expect("not poisoned");
        study_manifest(StudyInputs {
            system: &system,
            target,
            target_source: "a script's record".into(),
            method: strategy.name(),
            config: &setup.config,
            records: crate::records::RecordFormat::Csv,
            settings: settings(strategy),
        })?
    };
    manifest.begin(&setup.out_dir, setup.resume, "option 'resume'", (false, "option 'force'")).map_err(|e| o.invalid(e))
}
