//! Which `iterate` options apply to a study: one rule set for rigs of any channel count, so an
//! option the chosen method, excitation or rig would ignore is an error that names it.

use super::{IdentArg, IterateArgs};
use crate::error::{Error, Result};
use crate::study::Method;

/// The identification excitation the study uses: the given one, else sine on a one-channel rig
/// (the paper's) and random on others.
pub(super) fn ident_arg(args: &IterateArgs, one_channel: bool) -> IdentArg {
    args.ident.unwrap_or(if one_channel { IdentArg::Sine } else { IdentArg::Random })
}

/// Refuses every given option that would not affect the study.
pub(super) fn check_applicable(args: &IterateArgs, one_channel: bool) -> Result<()> {
    let method = args.method;
    let given = |flag: &'static str, set: bool| set.then_some(flag);
    let refuse = |flag: &str, why: String| Err(Error::invalid(format!("{flag} does not apply: {why}")));
    if method != Method::Sysid {
        let sysid_only = [
            given("--sysid-frf-rms", args.sysid_frf_rms.is_some()),
            given("--sysid-rate-of", args.sysid_rate_of.is_some()),
            given("--ident", args.ident.is_some()),
            given("--ident-amplitude", args.ident_amplitude.is_some()),
            given("--ident-frequency", args.ident_frequency.is_some()),
            given("--ident-rms", args.ident_rms.is_some()),
            given("--ident-seed", args.ident_seed.is_some()),
            given("--ident-repeats", args.ident_repeats.is_some()),
            given("--ident-record", args.ident_record.is_some()),
            given("--degree", args.degree.is_some()),
        ];
        if let Some(flag) = sysid_only.into_iter().flatten().next() {
            return refuse(
                flag,
                format!("it sets the identification of --method sysid, this study is {}", method.name()),
            );
        }
    }
    if method == Method::Inverse
        && let Some(flag) = [given("--fit-num", args.fit_num.is_some()), given("--fit-den", args.fit_den.is_some())]
            .into_iter()
            .flatten()
            .next()
    {
        return refuse(flag, "--method inverse estimates the inverse FRF directly, without a rational fit".into());
    }
    if one_channel && method == Method::Sysid && args.frf_rms.is_some() {
        return refuse(
            "--frf-rms",
            "sysid on a one-channel rig measures only the low-level FRF (--sysid-frf-rms)".into(),
        );
    }
    if one_channel && args.sysid_rate_of.is_some() {
        return refuse(
            "--sysid-rate-of",
            "transformed coordinates are built for rigs with several response channels; this rig has one".into(),
        );
    }
    if method == Method::Sysid {
        let (excitation, unused) = match ident_arg(args, one_channel) {
            IdentArg::Sine => (
                "sine",
                [given("--ident-rms", args.ident_rms.is_some()), given("--ident-seed", args.ident_seed.is_some())],
            ),
            IdentArg::Random => (
                "random",
                [
                    given("--ident-amplitude", args.ident_amplitude.is_some()),
                    given("--ident-frequency", args.ident_frequency.is_some()),
                ],
            ),
        };
        if let Some(flag) = unused.into_iter().flatten().next() {
            let default = if args.ident.is_none() { ", the default on this rig" } else { "" };
            return refuse(
                flag,
                format!("the identification excitation is {excitation} (--ident {excitation}{default})"),
            );
        }
    }
    Ok(())
}
