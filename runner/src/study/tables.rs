//! The tables of a study (paper Tables 1–4), as header and rows of text cells, shared by the
//! HTML report and the terminal.

use crate::frf::RationalModel;
use crate::ident::Nonlinearity;
use crate::iterate::IterationOutcome;

pub type Rows = (Vec<String>, Vec<Vec<String>>);

/// `run, error %[, true error %]`, run 0 being the zero drive at 100% (paper Tables 2 and 4).
pub fn convergence_rows(outcome: &IterationOutcome) -> Rows {
    let errors = outcome.error_percent();
    let true_errors = outcome.true_error_percent();
    let mut header = vec!["run".to_owned(), "error %".to_owned()];
    if true_errors.is_some() {
        header.push("true error %".to_owned());
    }
    let rows = errors
        .iter()
        .enumerate()
        .map(|(run, e)| {
            let mut row = vec![run.to_string(), format!("{e:.4}")];
            if let Some(t) = &true_errors {
                row.push(format!("{:.4}", t[run]));
            }
            row
        })
        .collect();
    (header, rows)
}

/// The identified polynomial's coefficients a0..ad (paper Tables 1 and 3), with the fit's
/// residual rms and the samples used.
pub fn coefficient_rows(nonlinearity: &Nonlinearity) -> Rows {
    let header = vec!["coefficient".to_owned(), "value".to_owned()];
    let mut rows: Vec<Vec<String>> = nonlinearity
        .polynomial
        .coefficients
        .iter()
        .enumerate()
        .map(|(k, a)| vec![format!("a{k}"), format!("{a:.5}")])
        .collect();
    rows.push(vec!["residual rms".into(), format!("{:.3e}", nonlinearity.residual_rms)]);
    rows.push(vec!["samples fitted".into(), nonlinearity.samples_used.to_string()]);
    for s in &nonlinearity.scores {
        rows.push(vec![format!("BIC, degree {}", s.degree), format!("{:.1}", s.bic)]);
    }
    (header, rows)
}

/// The rational fit: f_n and ζ of its denominator, k and c when the mass is known, residual.
pub fn frf_fit_rows(model: &RationalModel, mass: Option<f64>) -> Rows {
    let header = vec!["parameter".to_owned(), "value".to_owned()];
    let mut rows = Vec::new();
    if let Some(so) = model.second_order() {
        rows.push(vec!["f_n [Hz]".into(), format!("{:.5}", so.natural_frequency_hz)]);
        rows.push(vec!["zeta".into(), format!("{:.5}", so.damping_ratio)]);
    }
    if let Some(p) = mass.and_then(|m| model.mass_spring_damper(m).ok()) {
        rows.push(vec!["m (given) [kg]".into(), format!("{}", p.m)]);
        rows.push(vec!["k [N/m]".into(), format!("{:.3}", p.k)]);
        rows.push(vec!["c [N s/m]".into(), format!("{:.3}", p.c)]);
        rows.push(vec!["drive stiffness [N/m]".into(), format!("{:.3}", p.drive_stiffness)]);
    }
    rows.push(vec!["static gain".into(), format!("{:.5}", model.static_gain())]);
    rows.push(vec!["fit residual".into(), format!("{:.3e}", model.residual())]);
    rows.push(vec![
        "fit passes".into(),
        format!("{}{}", model.iterations(), if model.converged() { "" } else { " (not converged)" }),
    ]);
    (header, rows)
}

/// Left-aligned first column, right-aligned numbers, for a terminal.
pub fn text_table(header: &[String], rows: &[Vec<String>]) -> String {
    let cols = header.len();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let mut s = String::new();
        for (i, (cell, w)) in cells.iter().zip(&widths).enumerate().take(cols) {
            if i == 0 {
                s.push_str(&format!("{cell:<w$}"));
            } else {
                s.push_str(&format!("  {cell:>w$}"));
            }
        }
        s.push('\n');
        s
    };
    let mut out = line(header);
    for row in rows {
        out.push_str(&line(row));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_table_aligns_columns() {
        let t = text_table(
            &["run".into(), "error %".into()],
            &[vec!["0".into(), "100.0000".into()], vec!["10".into(), "0.1".into()]],
        );
        assert_eq!(t, "run   error %\n0    100.0000\n10        0.1\n");
    }
}
