//! Variable storage owned by the exporter and read and written by the plant through [`Var`] handles.

use crate::variable::{Causality, Var, VarType};

/// Current values of all declared variables, plus first-order input derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct Io {
    vars: &'static [Var],
    values: Vec<f64>,
    derivatives: Vec<f64>,
}

impl Io {
    /// Storage holding every variable's start value (0 where there is none).
    pub fn new(vars: &'static [Var]) -> Io {
        Io { vars, values: vars.iter().map(|v| v.start.unwrap_or(0.0)).collect(), derivatives: vec![0.0; vars.len()] }
    }

    pub fn vars(&self) -> &'static [Var] {
        self.vars
    }

    /// Position of a variable in the declaration, by type and value reference.
    pub fn position(&self, ty: VarType, vr: u32) -> Option<usize> {
        self.vars.iter().position(|v| v.vr == vr && v.ty == ty)
    }

    fn pos(&self, var: Var) -> usize {
        // A handle not in this plant's declaration is a programming error in the plant.
        self.position(var.ty, var.vr).unwrap_or_else(|| panic!("variable '{}' is not declared", var.name))
    }

    /// Value of a Real or Integer variable.
    pub fn get(&self, var: Var) -> f64 {
        self.values[self.pos(var)]
    }

    pub fn get_integer(&self, var: Var) -> i32 {
        self.values[self.pos(var)] as i32
    }

    pub fn get_bool(&self, var: Var) -> bool {
        self.values[self.pos(var)] != 0.0
    }

    /// Writes a value (outputs and locals from the plant).
    pub fn set(&mut self, var: Var, value: f64) {
        let p = self.pos(var);
        self.values[p] = value;
    }

    /// A real input's value at `t + tau` within a step, from its value and first derivative.
    pub fn input_at(&self, var: Var, tau: f64) -> f64 {
        let p = self.pos(var);
        self.values[p] + self.derivatives[p] * tau
    }

    /// A real input's first time derivative over the current step (0 without interpolation).
    pub fn input_derivative(&self, var: Var) -> f64 {
        self.derivatives[self.pos(var)]
    }

    pub fn value_at(&self, pos: usize) -> f64 {
        self.values[pos]
    }

    pub fn set_at(&mut self, pos: usize, value: f64) {
        self.values[pos] = value;
    }

    pub fn set_derivative_at(&mut self, pos: usize, der: f64) {
        self.derivatives[pos] = der;
    }

    /// Moves every real input along its derivative to the end of a step of length `h`.
    pub fn advance_inputs(&mut self, h: f64) {
        for (i, v) in self.vars.iter().enumerate() {
            if v.causality == Causality::Input && v.ty == VarType::Real {
                self.values[i] += self.derivatives[i] * h;
            }
        }
    }

    pub(crate) fn raw(&self) -> (&[f64], &[f64]) {
        (&self.values, &self.derivatives)
    }

    pub(crate) fn load_raw(&mut self, values: &[f64], derivatives: &[f64]) -> bool {
        if values.len() != self.values.len() || derivatives.len() != self.derivatives.len() {
            return false;
        }
        self.values.copy_from_slice(values);
        self.derivatives.copy_from_slice(derivatives);
        true
    }
}
