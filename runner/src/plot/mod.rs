//! Plots written as SVG (plotters, no system font dependencies).

pub mod frf;
