//! A commented rig file written from an FMU's model description (`runner init`), so that a
//! vendor FMU goes from archive to first simulation without reading its XML by hand. What the
//! FMU declares is filled in; what only the rig's owner knows (the actuator limits, a sample
//! rate the FMU does not suggest) is left as `FILL_IN`, which the loader refuses.

use std::fmt::Write;

use super::mass::mass_parameter;
use crate::fmu::{Causality, ModelDescription, Value, Variable};
use crate::simulate::host::DEFAULT_WATCHDOG_S;

use super::fill_in::MARKER;

/// The record length when the FMU's default experiment does not give one.
const DEFAULT_RECORD_LENGTH: usize = 2048;

/// The rig YAML for `md`, whose archive the file refers to as `fmu` (relative to the file).
pub fn skeleton(md: &ModelDescription, fmu: &str) -> String {
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "# Rig file for {} ({fmu}), written by `runner init` from its modelDescription.xml.",
        md.model_name
    );
    if let Some(tool) = &md.generation_tool {
        let _ = writeln!(w, "# The FMU was exported by {}.", one_line(tool));
    }
    let _ = writeln!(w, "# Replace every {MARKER} with a value: the runner refuses this file until none is left.");
    let _ = writeln!(w, "# Schema and options: README.md, \"Rig files\".");
    let _ = writeln!(w, "fmu: {}", scalar(fmu));

    let experiment = md.default_experiment.clone().unwrap_or_default();
    let rate = experiment.step_size.filter(|h| *h > 0.0 && h.is_finite()).map(|h| 1.0 / h);
    match rate {
        Some(fs) => {
            let _ = writeln!(
                w,
                "# Hz, from the FMU's default step size ({} s); the rig's own rate if it differs.",
                number(1.0 / fs)
            );
            let _ = writeln!(w, "sample_rate: {}", number(fs));
        }
        None => {
            let _ = writeln!(w, "# Hz: the FMU suggests no step size (no DefaultExperiment stepSize).");
            let _ = writeln!(w, "sample_rate: {MARKER}");
        }
    }
    let span = match (experiment.start_time.unwrap_or(0.0), experiment.stop_time) {
        (start, Some(stop)) if stop > start => Some(stop - start),
        _ => None,
    };
    match (rate, span) {
        (Some(fs), Some(span)) if (span * fs).round() >= 2.0 => {
            let _ = writeln!(w, "# samples: the FMU's default experiment, {} s.", number(span));
            let _ = writeln!(w, "record_length: {}", (span * fs).round() as usize);
        }
        _ => {
            let _ = writeln!(w, "# samples: a default; the FMU's default experiment does not give its length.");
            let _ = writeln!(w, "record_length: {DEFAULT_RECORD_LENGTH}");
        }
    }
    let _ = writeln!(
        w,
        "# auto: first-order hold if the FMU can interpolate inputs ({}), else a zero-order hold\n\
         # compensated by half a sample.",
        if md.capabilities.can_interpolate_inputs { "this one can" } else { "this one cannot" }
    );
    let _ = writeln!(w, "hold: auto");
    let _ = writeln!(
        w,
        "# process: the FMU runs in a host process of its own, so a crash or a hang in it ends the run\n\
         # with a message naming the call, not the runner; in-process: in the runner's process, a\n\
         # little faster, without the watchdog (for FMUs you trust)."
    );
    let _ = writeln!(w, "isolation: process");
    let _ = writeln!(w, "# seconds one FMI call may take before the host is stopped (isolation: process only).");
    let _ = writeln!(w, "watchdog: {}", number(DEFAULT_WATCHDOG_S));
    let _ = writeln!(
        w,
        "# seconds after which the rig has forgotten its start (the responses to one drive from any two\n\
         # starts agree): caps each periodic run's lead-in on long records. Unset: whole records (two).\n\
         # settling_time: 60"
    );

    let real = |v: &&Variable| matches!(v.value, Value::Real(_));
    // an FMI 3.0 FMU's slope inputs (der(x)) carry the hold of their drive: not drives themselves
    let slope = |v: &&Variable| md.input_derivatives.iter().any(|&(_, s)| s == v.value_reference);
    let inputs: Vec<&Variable> = md.with_causality(Causality::Input).filter(real).filter(|v| !slope(v)).collect();
    let _ = writeln!(
        w,
        "\n# Drive candidates: every Real input of the FMU. Keep the ones the rig drives, delete the rest."
    );
    let _ = writeln!(
        w,
        "# limits: the actuator's stroke (peak, in the channel's unit) and speed (rate, unit per second);\n\
         # drives beyond them are clipped. rate is optional: delete it for no rate limit."
    );
    if inputs.is_empty() {
        let _ = writeln!(w, "# The FMU has no Real input: a rig needs at least one.\ndrive: {MARKER}");
    } else {
        let _ = writeln!(w, "drive:");
        for v in &inputs {
            comment(w, "  ", v);
            let _ = writeln!(w, "  - name: {}", scalar(&v.name));
            let _ = writeln!(w, "    variable: {}", scalar(&v.name));
            if let Some(unit) = &v.unit {
                let _ = writeln!(w, "    unit: {}", scalar(unit));
            }
            let _ = writeln!(w, "    limits: {{ peak: {MARKER}, rate: {MARKER} }}");
        }
    }
    not_usable(w, md, Causality::Input, "drives");

    let outputs: Vec<&Variable> = md.with_causality(Causality::Output).filter(real).collect();
    let _ =
        writeln!(w, "\n# Response candidates: every Real output of the FMU. Delete those the rig does not measure.");
    if outputs.is_empty() {
        let _ = writeln!(w, "# The FMU has no Real output: a rig needs at least one.\nresponse: {MARKER}");
    } else {
        let _ = writeln!(w, "response:");
        for v in &outputs {
            comment(w, "  ", v);
            let unit = v.unit.as_ref().map(|u| format!(", unit: {}", scalar(u))).unwrap_or_default();
            let _ = writeln!(w, "  - {{ name: {}, variable: {}{unit} }}", scalar(&v.name), scalar(&v.name));
        }
    }
    not_usable(w, md, Causality::Output, "responses");

    let params: Vec<&Variable> = md.with_causality(Causality::Parameter).collect();
    let settable: Vec<(&Variable, String)> = params.iter().filter_map(|v| Some((*v, start(&v.value)?))).collect();
    let _ = writeln!(
        w,
        "\n# Parameters, at the FMU's start values; set before initialisation. Edit, or delete to keep the FMU's value."
    );
    if settable.is_empty() {
        let _ = writeln!(w, "parameters: {{}}");
    } else {
        let _ = writeln!(w, "parameters:");
        for (v, value) in &settable {
            let mut notes: Vec<String> = v.unit.iter().cloned().collect();
            notes.extend(v.description.as_deref().map(one_line));
            let note = if notes.is_empty() { String::new() } else { format!("  # {}", notes.join(", ")) };
            let _ = writeln!(w, "  {}: {value}{note}", scalar(&v.name));
        }
    }
    let other: Vec<String> = params
        .iter()
        .filter(|v| start(&v.value).is_none())
        .map(|v| {
            format!(
                "{} ({}{})",
                v.name,
                v.value.type_name(),
                if matches!(v.value, Value::Real(None) | Value::Integer(None) | Value::Boolean(None)) {
                    ", no start value"
                } else {
                    ""
                }
            )
        })
        .collect();
    if !other.is_empty() {
        let _ = writeln!(w, "# Not settable from a rig file: {}.", other.join(", "));
    }
    match mass_parameter(md) {
        Some(p) => {
            let _ = writeln!(w, "\n# The moving mass for k and c in `runner frf` is the FMU's parameter '{}'.", p.name);
        }
        None => {
            let _ = writeln!(
                w,
                "\n# The FMU has no mass parameter: for k and c in `runner frf`, give the moving mass here (kg).\n# mass: 100"
            );
        }
    }
    s
}

fn comment(w: &mut String, indent: &str, v: &Variable) {
    if let Some(d) = v.description.as_deref().filter(|d| !d.trim().is_empty()) {
        let _ = writeln!(w, "{indent}# {}", one_line(d));
    }
}

/// Inputs or outputs of other types, listed so that the user sees why they are missing.
fn not_usable(w: &mut String, md: &ModelDescription, causality: Causality, role: &str) {
    let other: Vec<String> = md
        .with_causality(causality)
        .filter(|v| !matches!(v.value, Value::Real(_)))
        .map(|v| format!("{} ({})", v.name, v.value.type_name()))
        .collect();
    if !other.is_empty() {
        let _ = writeln!(w, "# Not usable as {role} (only Real {causality}s are): {}.", other.join(", "));
    }
}

/// The start value as YAML, for the types a rig file can set.
fn start(value: &Value) -> Option<String> {
    match value {
        Value::Real(Some(v)) => Some(number(*v)),
        Value::Integer(Some(v)) => Some(v.to_string()),
        Value::Boolean(Some(v)) => Some(v.to_string()),
        _ => None,
    }
}

/// A number YAML reads back exactly: shortest round-trip digits, exponent for extremes.
fn number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// A YAML scalar: plain when that cannot be misread, else double-quoted.
fn scalar(text: &str) -> String {
    let mut chars = text.chars();
    let starts_well = match (chars.next(), chars.next()) {
        (Some(c), _) if c.is_ascii_alphabetic() || c == '_' || c == '/' => true,
        (Some('.'), Some(d)) => !d.is_ascii_digit(),
        _ => false,
    };
    let plain = starts_well
        && text.chars().all(|c| c.is_ascii_alphanumeric() || "_.-/".contains(c))
        && ![".inf", ".nan", "true", "false", "null", "yes", "no", "on", "off"].contains(&text.to_lowercase().as_str());
    if plain { text.to_owned() } else { format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\"")) }
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::{Rig, StartValue};
    use std::path::Path;

    const XML: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="Vendor" guid="{v}" generationTool="Tool 1">
  <CoSimulation modelIdentifier="vendor"/>
  <ModelVariables>
    <ScalarVariable name="body.mass" valueReference="0" causality="parameter" variability="fixed"><Real start="1.5e-7" unit="kg"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="1" causality="parameter" variability="tunable"><Real start="2.5e20"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="parameter" variability="fixed"><Boolean start="true"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed"><String start="x"/></ScalarVariable>
    <ScalarVariable name="force[1]" valueReference="2" causality="input" description="Actuator
      force"><Real start="0" unit="N"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="3" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output"><Real unit="1"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn writes_candidates_markers_and_exact_parameters() {
        let md = ModelDescription::parse(XML).unwrap();
        let text = skeleton(&md, "vendor.fmu");
        assert!(text.contains("sample_rate: FILL_IN"), "{text}");
        assert!(
            text.contains("  # Actuator force\n  - name: \"force[1]\"\n    variable: \"force[1]\"\n    unit: N\n"),
            "{text}"
        );
        assert!(text.contains("Not usable as drives (only Real inputs are): mode (Integer)."), "{text}");
        assert!(text.contains("  - { name: y, variable: y, unit: \"1\" }"), "{text}");
        assert!(text.contains("Not settable from a rig file: label (String)."), "{text}");
        assert!(text.contains("parameter 'body.mass'"), "{text}");
        // with the markers filled, the file loads and keeps every start value exactly
        let filled = text.replace("sample_rate: FILL_IN", "sample_rate: 100").replace(MARKER, "1.0");
        let rig = Rig::parse(Path::new("vendor.yaml"), &filled).unwrap();
        assert_eq!(rig.config.parameters["body.mass"], StartValue::Number(1.5e-7));
        assert_eq!(rig.config.parameters["gain"], StartValue::Number(2.5e20));
        assert_eq!(rig.config.parameters["on"], StartValue::Boolean(true));
        assert_eq!(rig.config.drive[0].unit.as_deref(), Some("N"));
        assert_eq!(rig.config.response[0].unit.as_deref(), Some("1"));
        assert_eq!(rig.config.record_length, DEFAULT_RECORD_LENGTH);
        // the isolation keys are written out, with the defaults the loader would take
        assert!(text.contains("\nisolation: process\n") && text.contains("\n# settling_time: 60\n"), "{text}");
        assert_eq!(rig.config.isolation, Some(crate::rig::Isolation::Process));
        assert_eq!(rig.watchdog_s(), DEFAULT_WATCHDOG_S);
        assert_eq!(rig.config.settling_time, None);
        // unfilled, the loader names the fields
        let err = Rig::parse(Path::new("vendor.yaml"), &text).unwrap_err().to_string();
        assert!(err.contains("vendor.yaml") && err.contains("sample_rate, drive 'force[1]' limits.peak"), "{err}");
    }
}
