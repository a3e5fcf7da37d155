//! Physical units in the FMI 2.0 model (section 2.2.2): a unit is the exponents of the SI base
//! units kg, m, s, A, K, mol, cd and rad, a factor and an offset, with
//! `value in SI base units = factor × value + offset`.
//!
//! This is the runner's one table of units. A unit name is looked up
//! 1. in the FMU's own `<UnitDefinitions>`: a `<Unit>` with a `<BaseUnit>`, or one of its
//!    `<DisplayUnit>`s (these take precedence over the table);
//! 2. in the table below (SI base and derived units with the SI prefixes, and the units a test
//!    rig meets: in, ft, lbf, psi, bar, deg, rpm, degC, degF, ...);
//! 3. as a product and quotient of those, in the Modelica/FMI spelling: `m/s2`, `N.s/m`,
//!    `kg.m2`, `1/m2`, `m/s^2`, `kg/(m.s)`.
//!
//! No crate fits this model: the units crates on crates.io either fix units at compile time
//! (`uom`, `dimensioned`), have no offset or no angle dimension (`runtime_units`), or are
//! GPL-licensed bindings (`gnu-units`); and none lets a model description's own definitions
//! take precedence. The table is kept small and tested against the FMI 2.0 standard's
//! examples.

use std::f64::consts::PI;
use std::fmt;

/// The SI base units of FMI 2.0's `<BaseUnit>`, in the standard's order.
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A unit as FMI 2.0 defines it: `SI value = factor × value + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Exponents of kg, m, s, A, K, mol, cd, rad ([`BASE_UNITS`]).
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

/// A `<DisplayUnit>` of an FMU unit: `display value = factor × unit value + offset`.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: f64,
    pub offset: f64,
}

/// A `<Unit>` of the model description's `<UnitDefinitions>`.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitDefinition {
    pub name: String,
    /// The `<BaseUnit>`; `None` when the FMU gives the name only (then the table interprets it).
    pub base: Option<Unit>,
    pub display_units: Vec<DisplayUnit>,
}

#[allow(clippy::too_many_arguments, reason = "one argument per SI base dimension, in the table's order")]
const fn dim(kg: i32, m: i32, s: i32, a: i32, k: i32, mol: i32, cd: i32, rad: i32) -> [i32; 8] {
    [kg, m, s, a, k, mol, cd, rad]
}

const NONE: [i32; 8] = dim(0, 0, 0, 0, 0, 0, 0, 0);

impl Unit {
    pub const fn new(exponents: [i32; 8], factor: f64, offset: f64) -> Unit {
        Unit { exponents, factor, offset }
    }

    /// Same dimension: values of one can be expressed in the other.
    pub fn compatible(&self, other: &Unit) -> bool {
        self.exponents == other.exponents
    }

    /// The dimension in words where it has a common name ("length", "force"), else in base
    /// units ("kg.m-1.s-1"); "dimensionless" without exponents.
    pub fn dimension(&self) -> String {
        let named = NAMED_DIMENSIONS.iter().find(|(e, _)| *e == self.exponents).map(|(_, n)| *n);
        match named {
            Some(n) => n.to_owned(),
            None => base_text(&self.exponents),
        }
    }

    fn powi(self, n: i32) -> Unit {
        Unit { exponents: self.exponents.map(|e| e * n), factor: self.factor.powi(n), offset: 0.0 }
    }

    fn times(self, other: Unit) -> Unit {
        let mut exponents = self.exponents;
        for (e, o) in exponents.iter_mut().zip(other.exponents) {
            *e += o;
        }
        Unit { exponents, factor: self.factor * other.factor, offset: 0.0 }
    }
}

/// `kg.m.s-2`: the exponents written as FMI unit names are.
fn base_text(exponents: &[i32; 8]) -> String {
    let parts: Vec<String> = BASE_UNITS
        .iter()
        .zip(exponents)
        .filter(|(_, e)| **e != 0)
        .map(|(u, e)| if *e == 1 { (*u).to_owned() } else { format!("{u}{e}") })
        .collect();
    if parts.is_empty() { "dimensionless".to_owned() } else { parts.join(".") }
}

const NAMED_DIMENSIONS: &[([i32; 8], &str)] = &[
    (NONE, "dimensionless"),
    (dim(0, 1, 0, 0, 0, 0, 0, 0), "length"),
    (dim(1, 0, 0, 0, 0, 0, 0, 0), "mass"),
    (dim(0, 0, 1, 0, 0, 0, 0, 0), "time"),
    (dim(0, 0, -1, 0, 0, 0, 0, 0), "frequency"),
    (dim(0, 0, 0, 1, 0, 0, 0, 0), "current"),
    (dim(0, 0, 0, 0, 1, 0, 0, 0), "temperature"),
    (dim(0, 0, 0, 0, 0, 1, 0, 0), "amount of substance"),
    (dim(0, 0, 0, 0, 0, 0, 1, 0), "luminous intensity"),
    (dim(0, 0, 0, 0, 0, 0, 0, 1), "angle"),
    (dim(0, 0, -1, 0, 0, 0, 0, 1), "angular velocity"),
    (dim(0, 0, -2, 0, 0, 0, 0, 1), "angular acceleration"),
    (dim(0, 1, -1, 0, 0, 0, 0, 0), "velocity"),
    (dim(0, 1, -2, 0, 0, 0, 0, 0), "acceleration"),
    (dim(1, 1, -2, 0, 0, 0, 0, 0), "force"),
    (dim(1, 2, -2, 0, 0, 0, 0, 0), "energy or torque"),
    (dim(1, -1, -2, 0, 0, 0, 0, 0), "pressure"),
    (dim(1, 2, -3, 0, 0, 0, 0, 0), "power"),
    (dim(1, 2, -3, -1, 0, 0, 0, 0), "voltage"),
    (dim(0, 2, 0, 0, 0, 0, 0, 0), "area"),
    (dim(0, 3, 0, 0, 0, 0, 0, 0), "volume"),
    (dim(0, 3, -1, 0, 0, 0, 0, 0), "volume flow"),
    (dim(1, 0, -2, 0, 0, 0, 0, 0), "stiffness"),
    (dim(1, 0, -1, 0, 0, 0, 0, 0), "damping"),
];

/// Atoms of the table: (name, exponents, factor, offset, takes SI prefixes).
const ATOMS: &[(&str, [i32; 8], f64, f64, bool)] = &[
    ("1", NONE, 1.0, 0.0, false),
    ("%", NONE, 0.01, 0.0, false),
    ("kg", dim(1, 0, 0, 0, 0, 0, 0, 0), 1.0, 0.0, false),
    ("g", dim(1, 0, 0, 0, 0, 0, 0, 0), 1e-3, 0.0, true),
    ("t", dim(1, 0, 0, 0, 0, 0, 0, 0), 1e3, 0.0, false),
    ("lb", dim(1, 0, 0, 0, 0, 0, 0, 0), 0.453_592_37, 0.0, false),
    ("m", dim(0, 1, 0, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("in", dim(0, 1, 0, 0, 0, 0, 0, 0), 0.0254, 0.0, false),
    ("ft", dim(0, 1, 0, 0, 0, 0, 0, 0), 0.3048, 0.0, false),
    ("s", dim(0, 0, 1, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("min", dim(0, 0, 1, 0, 0, 0, 0, 0), 60.0, 0.0, false),
    ("h", dim(0, 0, 1, 0, 0, 0, 0, 0), 3600.0, 0.0, false),
    ("Hz", dim(0, 0, -1, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("A", dim(0, 0, 0, 1, 0, 0, 0, 0), 1.0, 0.0, true),
    ("K", dim(0, 0, 0, 0, 1, 0, 0, 0), 1.0, 0.0, true),
    ("degC", dim(0, 0, 0, 0, 1, 0, 0, 0), 1.0, 273.15, false),
    ("°C", dim(0, 0, 0, 0, 1, 0, 0, 0), 1.0, 273.15, false),
    ("degF", dim(0, 0, 0, 0, 1, 0, 0, 0), 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0, false),
    ("°F", dim(0, 0, 0, 0, 1, 0, 0, 0), 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0, false),
    ("mol", dim(0, 0, 0, 0, 0, 1, 0, 0), 1.0, 0.0, true),
    ("cd", dim(0, 0, 0, 0, 0, 0, 1, 0), 1.0, 0.0, false),
    ("rad", dim(0, 0, 0, 0, 0, 0, 0, 1), 1.0, 0.0, true),
    ("deg", dim(0, 0, 0, 0, 0, 0, 0, 1), PI / 180.0, 0.0, false),
    ("°", dim(0, 0, 0, 0, 0, 0, 0, 1), PI / 180.0, 0.0, false),
    ("rev", dim(0, 0, 0, 0, 0, 0, 0, 1), 2.0 * PI, 0.0, false),
    ("rpm", dim(0, 0, -1, 0, 0, 0, 0, 1), 2.0 * PI / 60.0, 0.0, false),
    ("N", dim(1, 1, -2, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("Nm", dim(1, 2, -2, 0, 0, 0, 0, 0), 1.0, 0.0, false),
    ("lbf", dim(1, 1, -2, 0, 0, 0, 0, 0), 4.448_221_615_260_5, 0.0, false),
    ("Pa", dim(1, -1, -2, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("bar", dim(1, -1, -2, 0, 0, 0, 0, 0), 1e5, 0.0, true),
    ("psi", dim(1, -1, -2, 0, 0, 0, 0, 0), 6_894.757_293_168_361, 0.0, false),
    ("J", dim(1, 2, -2, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("W", dim(1, 2, -3, 0, 0, 0, 0, 0), 1.0, 0.0, true),
    ("V", dim(1, 2, -3, -1, 0, 0, 0, 0), 1.0, 0.0, true),
    ("l", dim(0, 3, 0, 0, 0, 0, 0, 0), 1e-3, 0.0, true),
    ("L", dim(0, 3, 0, 0, 0, 0, 0, 0), 1e-3, 0.0, true),
    ("gn", dim(0, 1, -2, 0, 0, 0, 0, 0), 9.806_65, 0.0, false),
];

/// SI prefixes (the ones engineering files use), as exact decimal literals.
const PREFIXES: &[(&str, f64)] = &[
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("h", 1e2),
    ("d", 1e-1),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("μ", 1e-6),
    ("n", 1e-9),
    ("p", 1e-12),
];

/// Why a unit name could not be interpreted.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitError(pub String);

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// Unit names as one FMU understands them: its definitions first, then the table.
#[derive(Clone, Copy, Debug, Default)]
pub struct Units<'a> {
    definitions: &'a [UnitDefinition],
}

impl<'a> Units<'a> {
    /// The table alone (no FMU definitions).
    pub fn table() -> Units<'static> {
        Units { definitions: &[] }
    }

    pub fn with_definitions(definitions: &'a [UnitDefinition]) -> Units<'a> {
        Units { definitions }
    }

    /// The unit `name` denotes.
    pub fn parse(&self, name: &str) -> Result<Unit, UnitError> {
        let text = name.trim();
        if text.is_empty() {
            return Err(UnitError("an empty unit name".into()));
        }
        if let Some(unit) = self.whole(text)? {
            return Ok(unit);
        }
        let mut parser = Parser { text, at: 0, units: self };
        let unit = parser.expression()?;
        if parser.at != text.len() {
            return Err(UnitError(format!(
                "unit '{text}': cannot read '{}' (write units as in m/s2, N.s/m, kg.m2 or 1/s)",
                &text[parser.at..]
            )));
        }
        Ok(unit)
    }

    /// A name defined as a whole: the FMU's own units and display units, then table atoms.
    fn whole(&self, text: &str) -> Result<Option<Unit>, UnitError> {
        for d in self.definitions {
            if d.name == text
                && let Some(base) = d.base
            {
                return Ok(Some(base));
            }
        }
        for d in self.definitions {
            if let Some(du) = d.display_units.iter().find(|du| du.name == text) {
                // SI = f_u · x_u + o_u and x_d = f_d · x_u + o_d, so SI = (f_u / f_d) · x_d + o_u − f_u o_d / f_d
                let parent = match d.base {
                    Some(b) => b,
                    None => Units::table()
                        .parse(&d.name)
                        .map_err(|e| UnitError(format!("display unit '{text}' of the FMU's unit '{}': {e}", d.name)))?,
                };
                if du.factor == 0.0 || !du.factor.is_finite() {
                    return Err(UnitError(format!("display unit '{text}' has factor {}", du.factor)));
                }
                return Ok(Some(Unit {
                    exponents: parent.exponents,
                    factor: parent.factor / du.factor,
                    offset: parent.offset - parent.factor * du.offset / du.factor,
                }));
            }
        }
        Ok(atom(text))
    }

    /// One symbol of a compound name: a defined name, a table atom or a prefixed SI atom.
    fn symbol(&self, text: &str) -> Result<Unit, UnitError> {
        if let Some(unit) = self.whole(text)? {
            return Ok(unit);
        }
        for (prefix, scale) in PREFIXES {
            if let Some(rest) = text.strip_prefix(prefix)
                && let Some(&(_, e, f, _, true)) = ATOMS.iter().find(|a| a.0 == rest)
            {
                return Ok(Unit { exponents: e, factor: scale * f, offset: 0.0 });
            }
        }
        Err(UnitError(format!("'{text}' is not a unit the runner knows")))
    }
}

fn atom(text: &str) -> Option<Unit> {
    ATOMS.iter().find(|a| a.0 == text).map(|&(_, e, f, o, _)| Unit { exponents: e, factor: f, offset: o })
}

/// expression := product ('/' denominator)* ; product := factor (('.' | '*' | '·') factor)* ;
/// denominator := factor | '(' expression ')' ; factor := symbol exponent? ; exponent := '^'? '-'? digits
struct Parser<'t, 'u> {
    text: &'t str,
    at: usize,
    units: &'u Units<'u>,
}

impl Parser<'_, '_> {
    fn peek(&self) -> Option<char> {
        self.text[self.at..].chars().next()
    }

    fn bump(&mut self) {
        if let Some(c) = self.peek() {
            self.at += c.len_utf8();
        }
    }

    fn expression(&mut self) -> Result<Unit, UnitError> {
        let mut unit = self.product()?;
        while self.peek() == Some('/') {
            self.bump();
            let denominator = if self.peek() == Some('(') {
                self.bump();
                let inner = self.expression()?;
                if self.peek() != Some(')') {
                    return Err(UnitError(format!("unit '{}': a '(' is not closed", self.text)));
                }
                self.bump();
                inner
            } else {
                self.factor()?
            };
            unit = unit.times(denominator.powi(-1));
        }
        Ok(unit)
    }

    fn product(&mut self) -> Result<Unit, UnitError> {
        let mut unit = self.factor()?;
        while matches!(self.peek(), Some('.' | '*' | '·')) {
            self.bump();
            unit = unit.times(self.factor()?);
        }
        Ok(unit)
    }

    fn factor(&mut self) -> Result<Unit, UnitError> {
        let start = self.at;
        if self.peek() == Some('1') {
            self.bump();
            return Ok(Unit::new(NONE, 1.0, 0.0));
        }
        while let Some(c) = self.peek() {
            if c.is_alphabetic() || matches!(c, '°' | '%' | '_') {
                self.bump();
            } else {
                break;
            }
        }
        let symbol = &self.text[start..self.at];
        if symbol.is_empty() {
            return Err(UnitError(format!("unit '{}': expected a unit name at '{}'", self.text, &self.text[start..])));
        }
        let unit = self.units.symbol(symbol)?;
        let exponent = self.exponent()?;
        if unit.offset != 0.0 && (exponent.is_some() || self.text.len() != symbol.len()) {
            return Err(UnitError(format!(
                "unit '{}': '{symbol}' has an offset (a temperature scale) and cannot be part of a compound unit",
                self.text
            )));
        }
        Ok(match exponent {
            Some(n) => unit.powi(n),
            None => unit,
        })
    }

    fn exponent(&mut self) -> Result<Option<i32>, UnitError> {
        let start = self.at;
        if self.peek() == Some('^') {
            self.bump();
        }
        let digits_from = self.at;
        if self.peek() == Some('-') {
            self.bump();
        }
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.bump();
        }
        let digits = &self.text[digits_from..self.at];
        if digits.is_empty() || digits == "-" {
            if self.at != start {
                return Err(UnitError(format!("unit '{}': an exponent must be an integer", self.text)));
            }
            return Ok(None);
        }
        digits.parse().map(Some).map_err(|_| UnitError(format!("unit '{}': exponent '{digits}'", self.text)))
    }
}

/// How a value in one unit becomes a value in another: `y = x · scale + shift`, or
/// `y = x / divisor + shift` when the ratio is the reciprocal of an integer (mm → m is a
/// division by 1000, exact to the last bit, not a multiplication by 0.001).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conversion {
    scale: Scale,
    shift: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scale {
    Multiply(f64),
    Divide(f64),
}

impl Conversion {
    /// From values in `from` to values in `to`; `None` when their dimensions differ.
    pub fn between(from: &Unit, to: &Unit) -> Option<Conversion> {
        if !from.compatible(to) {
            return None;
        }
        // y = (f_from · x + o_from − o_to) / f_to
        let ratio = from.factor / to.factor;
        let near = |r: f64| {
            let n = r.round();
            (n >= 1.0 && (r - n).abs() <= 8.0 * f64::EPSILON * n).then_some(n)
        };
        let scale = if let Some(n) = near(ratio) {
            Scale::Multiply(n)
        } else if let Some(n) = near(to.factor / from.factor) {
            Scale::Divide(n)
        } else {
            Scale::Multiply(ratio)
        };
        let shift = (from.offset - to.offset) / to.factor;
        Some(Conversion { scale, shift })
    }

    pub fn is_identity(&self) -> bool {
        self.shift == 0.0 && matches!(self.scale, Scale::Multiply(1.0) | Scale::Divide(1.0))
    }

    pub fn apply(&self, x: f64) -> f64 {
        let y = match self.scale {
            Scale::Multiply(k) => x * k,
            Scale::Divide(k) => x / k,
        };
        if self.shift == 0.0 { y } else { y + self.shift }
    }

    /// `× 1000`, `÷ 25.4`... for messages.
    pub fn describe(&self) -> String {
        let scale = match self.scale {
            Scale::Multiply(k) => format!("× {k}"),
            Scale::Divide(k) => format!("÷ {k}"),
        };
        if self.shift == 0.0 {
            scale
        } else {
            format!("{scale} {} {}", if self.shift < 0.0 { "−" } else { "+" }, self.shift.abs())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(name: &str) -> Unit {
        Units::table().parse(name).unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    fn convert(x: f64, from: &str, to: &str) -> f64 {
        Conversion::between(&unit(from), &unit(to)).unwrap().apply(x)
    }

    /// The `<UnitDefinitions>` example of the FMI 2.0 standard (section 2.2.2), as the
    /// model-description parser reads it.
    fn standard_definitions() -> Vec<UnitDefinition> {
        let base = |e, factor, offset| Some(Unit::new(e, factor, offset));
        vec![
            UnitDefinition {
                name: "N".into(),
                base: base(dim(1, 1, -2, 0, 0, 0, 0, 0), 1.0, 0.0),
                display_units: vec![],
            },
            UnitDefinition {
                name: "rad/s".into(),
                base: base(dim(0, 0, -1, 0, 0, 0, 0, 1), 1.0, 0.0),
                display_units: vec![DisplayUnit { name: "deg/s".into(), factor: 57.295_779_513_082_32, offset: 0.0 }],
            },
            UnitDefinition {
                name: "bar".into(),
                base: base(dim(1, -1, -2, 0, 0, 0, 0, 0), 1e5, 0.0),
                display_units: vec![],
            },
            UnitDefinition {
                name: "km/h".into(),
                base: base(dim(0, 1, -1, 0, 0, 0, 0, 0), 0.277_777_777_777_777_8, 0.0),
                display_units: vec![],
            },
            UnitDefinition {
                name: "degC".into(),
                base: base(dim(0, 0, 0, 0, 1, 0, 0, 0), 1.0, 273.15),
                display_units: vec![DisplayUnit { name: "degF".into(), factor: 1.8, offset: 32.0 }],
            },
        ]
    }

    #[test]
    fn the_standards_examples() {
        let defs = standard_definitions();
        let fmu = Units::with_definitions(&defs);
        let c = |x: f64, from: &str, to: &str| {
            Conversion::between(&fmu.parse(from).unwrap(), &fmu.parse(to).unwrap()).unwrap().apply(x)
        };
        // N = kg.m/s2; 1 bar = 1e5 Pa; 36 km/h = 10 m/s
        assert_eq!(fmu.parse("N").unwrap().exponents, unit("kg.m/s2").exponents);
        assert!((c(1.0, "bar", "Pa") - 1e5).abs() < 1e-9);
        assert!((c(36.0, "km/h", "m/s") - 10.0).abs() < 1e-12);
        // display units: 180 deg/s = pi rad/s; 212 degF = 100 degC = 373.15 K
        assert!((c(180.0, "deg/s", "rad/s") - PI).abs() < 1e-12);
        assert!((c(212.0, "degF", "degC") - 100.0).abs() < 1e-9);
        assert!((c(100.0, "degC", "K") - 373.15).abs() < 1e-12);
        assert!((c(32.0, "degF", "K") - 273.15).abs() < 1e-9);
        assert_eq!(fmu.parse("rad/s").unwrap().dimension(), "angular velocity");
    }

    #[test]
    fn the_fmus_definitions_take_precedence() {
        // an FMU that calls a hundredth of a metre "cm" differently from SI would be odd, but it
        // decides: here "in" is defined as the FMU's own 0.025 m
        let defs = vec![UnitDefinition {
            name: "in".into(),
            base: Some(Unit::new(dim(0, 1, 0, 0, 0, 0, 0, 0), 0.025, 0.0)),
            display_units: vec![],
        }];
        let fmu = Units::with_definitions(&defs);
        assert_eq!(fmu.parse("in").unwrap().factor, 0.025);
        assert_eq!(Units::table().parse("in").unwrap().factor, 0.0254);
        // a <Unit> without <BaseUnit> says nothing: the table reads the name
        let bare = vec![UnitDefinition { name: "mm".into(), base: None, display_units: vec![] }];
        assert_eq!(Units::with_definitions(&bare).parse("mm").unwrap().factor, 1e-3);
    }

    #[test]
    fn compound_names_and_prefixes() {
        assert_eq!(unit("m/s2").exponents, dim(0, 1, -2, 0, 0, 0, 0, 0));
        assert_eq!(unit("m/s^2"), unit("m/s2"));
        assert_eq!(unit("m.s-2").exponents, unit("m/s2").exponents);
        assert_eq!(unit("N.s/m").exponents, dim(1, 0, -1, 0, 0, 0, 0, 0));
        assert_eq!(unit("kg.m2").exponents, dim(1, 2, 0, 0, 0, 0, 0, 0));
        assert_eq!(unit("1/m2").exponents, dim(0, -2, 0, 0, 0, 0, 0, 0));
        assert_eq!(unit("kg/(m.s)").exponents, dim(1, -1, -1, 0, 0, 0, 0, 0));
        assert_eq!(unit("N.m").exponents, unit("Nm").exponents);
        assert_eq!(unit("mm").factor, 1e-3);
        assert_eq!(unit("kN").factor, 1e3);
        assert_eq!(unit("min").factor, 60.0);
        assert_eq!(unit("ms").factor, 1e-3);
        assert_eq!(unit("mrad").factor, 1e-3);
        assert_eq!(unit("µm").factor, 1e-6);
        assert_eq!(unit("MPa").factor, 1e6);
        assert_eq!(unit("mg").factor, 1e-6);
        assert_eq!(unit("s").dimension(), "time");
        assert_eq!(unit("m").dimension(), "length");
        assert_eq!(unit("A.s").dimension(), "s.A");
        for bad in ["furlong", "m/", "m^x", "degC/s", "degC2", "kg/(m.s", "m s"] {
            assert!(Units::table().parse(bad).is_err(), "{bad} parsed");
        }
        assert_eq!(
            Units::table().parse("degC/s").unwrap_err().to_string(),
            "unit 'degC/s': 'degC' has an offset (a temperature scale) and cannot be part of a compound unit"
        );
        assert_eq!(
            Units::table().parse("furlong").unwrap_err().to_string(),
            "'furlong' is not a unit the runner knows"
        );
    }

    #[test]
    fn conversions_are_exact_where_the_ratio_is_an_integer() {
        // mm → m divides by 1000: exactly the value written in metres
        for x in [1.234_567_890_123_456_7, -0.001, 3.0e-7, 12345.678] {
            assert_eq!(convert(x * 1000.0, "mm", "m"), x * 1000.0 / 1000.0);
            assert_eq!(convert(x, "m", "mm"), x * 1000.0);
            assert_eq!(convert(x, "kN", "N"), x * 1000.0);
        }
        assert_eq!(convert(1.0, "in", "m"), 0.0254);
        assert_eq!(convert(0.0254, "m", "in"), 1.0);
        assert!((convert(180.0, "deg", "rad") - PI).abs() < 1e-15);
        assert!((convert(PI, "rad", "deg") - 180.0).abs() < 1e-12);
        assert!((convert(1.0, "lbf", "N") - 4.448_221_615_260_5).abs() < 1e-15);
        assert!((convert(1.0, "gn", "m/s2") - 9.806_65).abs() < 1e-15);
        assert!(Conversion::between(&unit("m"), &unit("m")).unwrap().is_identity());
        assert!(Conversion::between(&unit("N.m"), &unit("Nm")).unwrap().is_identity());
        assert!(Conversion::between(&unit("s"), &unit("m")).is_none());
        assert_eq!(Conversion::between(&unit("mm"), &unit("m")).unwrap().describe(), "÷ 1000");
        assert_eq!(Conversion::between(&unit("kN"), &unit("N")).unwrap().describe(), "× 1000");
    }
}
