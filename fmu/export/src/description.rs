//! `modelDescription.xml` in the FMI 2.0 or 3.0 schema, generated from the plant's declaration.
//! The GUID (3.0: the instantiation token) is a hash of the rest of the description, so any
//! change to the declaration changes it.
//!
//! Both schemas write the same skeleton ([`render`]): the root element, `<CoSimulation>`, the
//! units, the log categories, the default experiment, the variables and the model structure.
//! What differs is named in a [`Schema`] and written by `description2` and `description3`: the
//! root's and `<CoSimulation>`'s attributes, how a variable is written, and whether the model
//! structure refers to variables by index (2.0) or value reference (3.0).

use std::collections::BTreeSet;
use std::fmt::Write;

use crate::layout3::Layout3;
use crate::logger::STANDARD_CATEGORIES;
use crate::plant::Plant;
use crate::variable::{Causality, Initial, Var, VarType, Variability, check_declaration};

/// The model description text and its GUID.
pub struct Description {
    pub xml: String,
    /// The same text as a C string, for the exported `fmu_export_model_description` symbol.
    pub xml_c: std::ffi::CString,
    pub guid: String,
    /// 64-bit digest of the GUID, stamped into serialized states.
    pub guid_hash: u64,
    /// The value references FMI 3.0 adds (time, input slopes); `None` for FMI 2.0.
    pub layout3: Option<Layout3>,
}

const GUID_PLACEHOLDER: &str = "@GUID@";

impl Description {
    /// The FMI 2.0 description.
    pub fn of<P: Plant>() -> Result<Description, String> {
        check_declaration(P::VARIABLES)?;
        Description::hashed(crate::description2::render::<P>(GUID_PLACEHOLDER), None)
    }

    /// The FMI 3.0 description of the same declaration, with the time and the input slopes
    /// of [`Layout3`].
    pub fn of_fmi3<P: Plant>() -> Result<Description, String> {
        check_declaration(P::VARIABLES)?;
        let layout = Layout3::of(P::VARIABLES)?;
        Description::hashed(crate::description3::render::<P>(GUID_PLACEHOLDER, &layout), Some(layout))
    }

    fn hashed(body: String, layout3: Option<Layout3>) -> Result<Description, String> {
        let (hi, lo) =
            (fnv1a64(body.as_bytes(), 0xcbf2_9ce4_8422_2325), fnv1a64(body.as_bytes(), 0x8422_2325_cbf2_9ce4));
        let guid = format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            hi >> 32,
            (hi >> 16) & 0xffff,
            hi & 0xffff,
            lo >> 48,
            lo & 0xffff_ffff_ffff
        );
        let xml = body.replace(GUID_PLACEHOLDER, &guid);
        let xml_c =
            std::ffi::CString::new(xml.clone()).map_err(|_| "model description contains a NUL byte".to_string())?;
        Ok(Description { xml, xml_c, guid, guid_hash: hi ^ lo.rotate_left(17), layout3 })
    }
}

fn fnv1a64(bytes: &[u8], basis: u64) -> u64 {
    bytes.iter().fold(basis, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}

/// What one FMI version writes differently in the shared skeleton.
pub(crate) struct Schema<'a> {
    /// `fmiVersion`.
    pub fmi_version: &'static str,
    /// The attribute that carries the GUID placeholder: `guid` or `instantiationToken`.
    pub token_attribute: &'static str,
    /// Attributes of the root element after the common ones (with a leading space).
    pub root_attributes: &'static str,
    /// Attributes of `<CoSimulation>` after `modelIdentifier` (with a leading space).
    pub co_simulation_attributes: &'static str,
    /// `<UnitDefinitions>`, in order; the element is left out where there are none.
    pub units: BTreeSet<String>,
    /// Writes the elements inside `<ModelVariables>`.
    pub variables: &'a dyn Fn(&mut String),
    /// Writes the elements inside `<ModelStructure>`.
    pub structure: &'a dyn Fn(&mut String),
}

/// The description of plant `P` in `schema`, with `token` in its token attribute.
pub(crate) fn render<P: Plant>(token: &str, schema: Schema) -> String {
    let info = P::INFO;
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="{}" modelName="{}" {}="{}" description="{}" author="{}" version="{}" generationTool="rig-iteration fmu-export {}" variableNamingConvention="flat"{}>"#,
        schema.fmi_version,
        esc(info.model_name),
        schema.token_attribute,
        token,
        esc(info.description),
        esc(info.author),
        esc(info.version),
        env!("CARGO_PKG_VERSION"),
        schema.root_attributes
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}"{}/>"#,
        esc(info.model_identifier),
        schema.co_simulation_attributes
    );
    if !schema.units.is_empty() {
        let _ = writeln!(x, "  <UnitDefinitions>");
        for u in &schema.units {
            let _ = writeln!(x, r#"    <Unit name="{}"/>"#, esc(u));
        }
        let _ = writeln!(x, "  </UnitDefinitions>");
    }
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in STANDARD_CATEGORIES.iter().chain(info.log_categories) {
        let _ = writeln!(x, r#"    <Category name="{}" description="{}"/>"#, esc(name), esc(description));
    }
    let _ = writeln!(x, "  </LogCategories>");
    let d = info.default_experiment;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{:?}" stopTime="{:?}" tolerance="{:?}" stepSize="{:?}"/>"#,
        d.start_time, d.stop_time, d.tolerance, d.step_size
    );
    let _ = writeln!(x, "  <ModelVariables>");
    (schema.variables)(&mut x);
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    (schema.structure)(&mut x);
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// The plant's units.
pub(crate) fn units(vars: &[Var]) -> impl Iterator<Item = String> + '_ {
    vars.iter().filter_map(|v| v.unit.map(str::to_owned))
}

/// ` name="…" valueReference="…" description="…" causality="…" variability="…"`, and
/// ` initial="…"` where declared: a variable's attributes in both schemas.
pub(crate) fn write_attributes(x: &mut String, v: &Var) {
    let _ = write!(
        x,
        r#" name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        esc(v.name),
        v.vr,
        esc(v.description),
        causality(v.causality),
        variability(v.variability)
    );
    if let Some(init) = v.initial {
        let _ = write!(x, r#" initial="{}""#, initial(init));
    }
}

/// The `start` attribute's text.
pub(crate) fn start_text(v: &Var, start: f64) -> String {
    match v.ty {
        VarType::Real => format!("{start:?}"),
        VarType::Integer => format!("{}", start as i32),
        VarType::Boolean => (if start != 0.0 { "true" } else { "false" }).to_string(),
    }
}

pub(crate) fn is_output(v: &Var) -> bool {
    v.causality == Causality::Output
}

/// The variables of `<InitialUnknowns>` (2.0) or `<InitialUnknown>` (3.0).
pub(crate) fn is_initial_unknown(v: &Var) -> bool {
    (is_output(v) && matches!(v.effective_initial(), Some(Initial::Approx | Initial::Calculated)))
        || v.causality == Causality::CalculatedParameter
}

/// ` dependencies="…"`, each variable an output depends on named by `id` (of its position), or
/// nothing when the output declares none (then it may depend on every input).
pub(crate) fn dependencies(vars: &[Var], v: &Var, id: impl Fn(usize) -> String) -> String {
    match v.depends_on {
        None => String::new(),
        Some(names) => {
            let ids: Vec<String> =
                names.iter().filter_map(|n| vars.iter().position(|w| w.name == *n)).map(id).collect();
            format!(r#" dependencies="{}""#, ids.join(" "))
        }
    }
}

pub(crate) fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}
