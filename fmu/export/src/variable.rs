//! Variable declarations: the single source for both the C ABI and `modelDescription.xml`.

/// FMI 2.0 `causality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 `variability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The scalar types a plant may declare. Strings are not needed by rig plants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

/// One scalar variable, declared once by the plant author as a `const`.
///
/// The same value is the handle the plant uses to read and write the variable
/// (see [`crate::Io`]) and the source of its `<ScalarVariable>` element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Var {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// Start value; integers and booleans are stored exactly as f64 (0.0/1.0 for booleans).
    pub start: Option<f64>,
    pub unit: Option<&'static str>,
    pub description: &'static str,
    /// For outputs: the names of the variables it depends on directly (`dependencies` in
    /// `ModelStructure`). `None` means "may depend on all", as FMI 2.0 defines an absent list.
    pub depends_on: Option<&'static [&'static str]>,
}

impl Var {
    const fn base(name: &'static str, vr: u32, ty: VarType, causality: Causality, variability: Variability) -> Var {
        Var {
            name,
            vr,
            ty,
            causality,
            variability,
            initial: None,
            start: None,
            unit: None,
            description: "",
            depends_on: None,
        }
    }

    /// A fixed real parameter with a start value (`initial="exact"`).
    pub const fn parameter(name: &'static str, vr: u32, start: f64) -> Var {
        let mut v = Var::base(name, vr, VarType::Real, Causality::Parameter, Variability::Fixed);
        v.initial = Some(Initial::Exact);
        v.start = Some(start);
        v
    }

    /// A fixed integer parameter with a start value.
    pub const fn integer_parameter(name: &'static str, vr: u32, start: i32) -> Var {
        let mut v = Var::parameter(name, vr, start as f64);
        v.ty = VarType::Integer;
        v
    }

    /// A continuous real input with a start value (inputs require one in FMI 2.0).
    pub const fn input(name: &'static str, vr: u32, start: f64) -> Var {
        let mut v = Var::base(name, vr, VarType::Real, Causality::Input, Variability::Continuous);
        v.start = Some(start);
        v
    }

    /// A continuous real output, computed by the plant (`initial="calculated"`, no start).
    pub const fn output(name: &'static str, vr: u32) -> Var {
        let mut v = Var::base(name, vr, VarType::Real, Causality::Output, Variability::Continuous);
        v.initial = Some(Initial::Calculated);
        v
    }

    /// Makes a parameter tunable: it may then be changed between steps.
    pub const fn tunable(mut self) -> Var {
        self.variability = Variability::Tunable;
        self
    }

    /// Declares the direct dependencies of an output (empty: it is a function of the state only).
    pub const fn depends_on(mut self, names: &'static [&'static str]) -> Var {
        self.depends_on = Some(names);
        self
    }

    pub const fn unit(mut self, unit: &'static str) -> Var {
        self.unit = Some(unit);
        self
    }

    pub const fn describe(mut self, description: &'static str) -> Var {
        self.description = description;
        self
    }

    /// The effective `initial`, with the FMI 2.0 defaults filled in (table in section 2.2.7).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (Causality::Output | Causality::Local, Variability::Constant) => Some(Initial::Exact),
            (Causality::Output | Causality::Local, _) => Some(Initial::Calculated),
            (Causality::Input | Causality::Independent, _) => None,
        }
    }

    /// FMI 2.0 requires a start value exactly when `initial` is exact/approx or the variable is an input.
    pub fn requires_start(&self) -> bool {
        self.causality == Causality::Input || matches!(self.effective_initial(), Some(Initial::Exact | Initial::Approx))
    }
}

/// Checks a declaration against the FMI 2.0 rules on causality, variability, initial and start.
///
/// Called by the XML generator and at instantiation, so an invalid plant can never be exported
/// or run silently.
pub fn check_declaration(vars: &[Var]) -> Result<(), String> {
    use Causality as C;
    use Variability as V;
    let mut seen_vr = std::collections::HashSet::new();
    let mut seen_name = std::collections::HashSet::new();
    for v in vars {
        if !seen_vr.insert((v.ty as u8, v.vr)) {
            return Err(format!("variable '{}': value reference {} is used twice for the same type", v.name, v.vr));
        }
        if !seen_name.insert(v.name) {
            return Err(format!("variable '{}' is declared twice", v.name));
        }
        let ok = matches!(
            (v.causality, v.variability),
            (C::Parameter | C::CalculatedParameter, V::Fixed | V::Tunable)
                | (C::Input, V::Discrete | V::Continuous)
                | (C::Output, V::Constant | V::Discrete | V::Continuous)
                | (C::Local, _)
                | (C::Independent, V::Continuous)
        );
        if !ok {
            return Err(format!(
                "variable '{}': causality {:?} with variability {:?} is not allowed",
                v.name, v.causality, v.variability
            ));
        }
        if v.variability == V::Continuous && v.ty != VarType::Real {
            return Err(format!("variable '{}': only Real variables can be continuous", v.name));
        }
        if let Some(init) = v.initial {
            let allowed: &[Initial] = match (v.causality, v.variability) {
                (C::Parameter, _) => &[Initial::Exact],
                (C::CalculatedParameter, _) => &[Initial::Approx, Initial::Calculated],
                (C::Input | C::Independent, _) => &[],
                (_, V::Constant) => &[Initial::Exact],
                (C::Output | C::Local, _) => &[Initial::Exact, Initial::Approx, Initial::Calculated],
            };
            if !allowed.contains(&init) {
                return Err(format!(
                    "variable '{}': initial {:?} is not allowed for causality {:?}",
                    v.name, init, v.causality
                ));
            }
        }
        if v.requires_start() && v.start.is_none() {
            return Err(format!("variable '{}' needs a start value", v.name));
        }
        if !v.requires_start() && v.start.is_some() {
            return Err(format!("variable '{}' must not have a start value (initial is calculated)", v.name));
        }
        if let Some(deps) = v.depends_on {
            if v.causality != C::Output {
                return Err(format!("variable '{}': only outputs declare dependencies", v.name));
            }
            for d in deps {
                let Some(dep) = vars.iter().find(|w| w.name == *d) else {
                    return Err(format!("variable '{}' depends on undeclared variable '{d}'", v.name));
                };
                if !matches!(dep.causality, C::Input) {
                    return Err(format!(
                        "variable '{}': dependency '{d}' must be an input (states are implicit in co-simulation)",
                        v.name
                    ));
                }
            }
        }
        if v.ty == VarType::Boolean && v.unit.is_some() {
            return Err(format!("variable '{}': a Boolean has no unit", v.name));
        }
    }
    Ok(())
}
