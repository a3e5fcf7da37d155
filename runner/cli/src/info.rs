//! `runner info <fmu>`: what an FMU (FMI 2.0 or 3.0) declares, without loading its binary.
//! A 3.0 description shows the same fields; types carry their 3.0 names (Float64, Int32), and
//! the input derivatives that carry the first-order hold are listed.

use std::path::Path;

use runner_rig::fmu::{self, ModelDescription, binary_entry};
use runner_study::error::Result;

pub fn run(path: &Path) -> Result<()> {
    let inspection = fmu::inspect(path)?;
    print!("{}", render(&inspection.description, &inspection.binaries));
    Ok(())
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

fn opt(v: Option<f64>, unit: &str) -> String {
    let number =
        |v: f64| if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) { format!("{v:e}") } else { format!("{v}") };
    v.map(|v| format!("{}{unit}", number(v))).unwrap_or_else(|| "-".into())
}

/// The type as the FMU's standard names it: FMI 3.0 calls Real Float64 and Integer Int32.
fn type_name(md: &ModelDescription, value: &runner_rig::fmu::Value) -> String {
    match (md.is_fmi3(), value.type_name()) {
        (true, "Real") => "Float64".into(),
        (true, "Integer") => "Int32".into(),
        (_, other) => other.to_owned(),
    }
}

pub fn render(md: &ModelDescription, binaries: &[String]) -> String {
    let mut s = String::new();
    let line = |s: &mut String, k: &str, v: &str| s.push_str(&format!("{k:<20}{v}\n"));
    line(&mut s, "Model name:", &md.model_name);
    line(&mut s, "FMI version:", &md.fmi_version);
    line(&mut s, "GUID:", &md.guid);
    line(&mut s, "Generation tool:", md.generation_tool.as_deref().unwrap_or("-"));
    if let Some(d) = &md.description {
        line(&mut s, "Description:", d);
    }
    line(&mut s, "Model identifier:", &md.model_identifier);
    line(&mut s, "Interfaces:", if md.has_model_exchange { "Co-Simulation, Model Exchange" } else { "Co-Simulation" });
    let binary = binary_entry(md);
    let present = binaries.contains(&binary);
    line(&mut s, "Platform binary:", &format!("{binary} ({})", if present { "present" } else { "MISSING" }));
    let c = &md.capabilities;
    s.push_str("Capabilities:\n");
    for (name, value) in [
        ("canInterpolateInputs", yes(c.can_interpolate_inputs).to_owned()),
        ("canHandleVariableCommunicationStepSize", yes(c.can_handle_variable_communication_step_size).to_owned()),
        ("canGetAndSetFMUstate", yes(c.can_get_and_set_fmu_state).to_owned()),
        ("canSerializeFMUstate", yes(c.can_serialize_fmu_state).to_owned()),
        ("providesDirectionalDerivative", yes(c.provides_directional_derivative).to_owned()),
        ("canBeInstantiatedOnlyOncePerProcess", yes(c.can_be_instantiated_only_once_per_process).to_owned()),
        ("needsExecutionTool", yes(c.needs_execution_tool).to_owned()),
        ("maxOutputDerivativeOrder", c.max_output_derivative_order.to_string()),
    ] {
        s.push_str(&format!("  {name:<40}{value}\n"));
    }
    if md.is_fmi3() {
        let name = |vr: u32| md.variables.iter().find(|v| v.value_reference == vr).map_or("?", |v| v.name.as_str());
        let pairs: Vec<String> =
            md.input_derivatives.iter().map(|&(u, d)| format!("{} = d({})/dt", name(d), name(u))).collect();
        line(&mut s, "Input derivatives:", if pairs.is_empty() { "-".into() } else { pairs.join(", ") }.as_str());
    }
    match &md.default_experiment {
        Some(d) => line(
            &mut s,
            "Default experiment:",
            &format!(
                "start {}, stop {}, step {}, tolerance {}",
                opt(d.start_time, " s"),
                opt(d.stop_time, " s"),
                opt(d.step_size, " s"),
                opt(d.tolerance, "")
            ),
        ),
        None => line(&mut s, "Default experiment:", "-"),
    }
    if !md.warnings.is_empty() {
        s.push_str("Warnings (tolerated):\n");
        for w in &md.warnings {
            s.push_str(&format!("  {w}\n"));
        }
    }
    s.push_str(&format!("Variables ({}):\n", md.variables.len()));
    let header = ["name", "vr", "causality", "variability", "type", "start", "unit", "description"];
    let rows: Vec<[String; 8]> = md
        .variables
        .iter()
        .map(|v| {
            [
                v.name.clone(),
                v.value_reference.to_string(),
                v.causality.to_string(),
                v.variability.to_string(),
                type_name(md, &v.value),
                v.value.start_text(),
                v.unit.clone().unwrap_or_default(),
                v.description.clone().unwrap_or_default(),
            ]
        })
        .collect();
    let mut widths = header.map(str::len);
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let fmt_row = |cells: &[&str]| {
        let mut out = String::from(" ");
        for (i, (cell, w)) in cells.iter().zip(widths).enumerate() {
            if i + 1 == cells.len() {
                out.push_str(&format!(" {cell}"));
            } else {
                out.push_str(&format!(" {cell:<w$}"));
            }
        }
        out.trim_end().to_owned() + "\n"
    };
    s.push_str(&fmt_row(&header));
    for row in &rows {
        s.push_str(&fmt_row(&row.each_ref().map(String::as_str)));
    }
    s
}
