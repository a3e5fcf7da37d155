//! The tables of a study (paper Tables 1–4), as header and rows of text cells, shared by the
//! HTML report and the terminal; one layout for rigs of any channel count.

use runner_core::frf::RationalModel;
use runner_core::ident::ResponseNonlinearity;
use runner_core::iterate::IterationOutcome;

pub type Rows = (Vec<String>, Vec<Vec<String>>);

/// `run, error %[, true error %][, <channel> %...]`, run 0 being the zero drive at 100% (paper
/// Tables 2 and 4); the per-channel columns only when there are several response channels.
pub fn convergence_rows(outcome: &IterationOutcome, response_names: &[String]) -> Rows {
    let errors = outcome.error_percent();
    let true_errors = outcome.true_error_percent();
    let mut header = vec!["run".to_owned(), "error %".to_owned()];
    if true_errors.is_some() {
        header.push("true error %".to_owned());
    }
    let per: Vec<Vec<f64>> = if response_names.len() > 1 {
        header.extend(response_names.iter().map(|n| format!("{n} %")));
        (0..response_names.len()).map(|c| outcome.channel_error_percent(c)).collect()
    } else {
        Vec::new()
    };
    let rows = (0..errors.len())
        .map(|run| {
            let mut row = vec![run.to_string(), format!("{:.4}", errors[run])];
            if let Some(t) = &true_errors {
                row.push(format!("{:.4}", t[run]));
            }
            row.extend(per.iter().map(|p| format!("{:.4}", p[run])));
            row
        })
        .collect();
    (header, rows)
}

/// The identified polynomials' coefficients. One term (a one-channel rig): `coefficient,
/// value` rows a0..ad with the residual rms, the samples fitted and the BIC per degree (paper
/// Tables 1 and 3). Several: `drive, response, a0, a1, ..., residual rms` per q_ij, the
/// residual once per drive channel.
pub fn coefficient_rows(q: &ResponseNonlinearity, drive_names: &[String], response_names: &[String]) -> Rows {
    let scores = q.scores.iter().map(|s| vec![format!("BIC, degree {}", s.degree), format!("{:.1}", s.bic)]);
    if let [row] = &q.terms[..]
        && let [Some(p)] = &row[..]
    {
        let header = vec!["coefficient".to_owned(), "value".to_owned()];
        let mut rows: Vec<Vec<String>> =
            p.coefficients.iter().enumerate().map(|(k, a)| vec![format!("a{k}"), format!("{a:.5}")]).collect();
        rows.push(vec!["residual rms".into(), format!("{:.3e}", q.residual_rms[0])]);
        rows.push(vec!["samples fitted".into(), q.samples_used.to_string()]);
        rows.extend(scores);
        return (header, rows);
    }
    let degree = q.terms.iter().flatten().flatten().map(|p| p.coefficients.len()).max().unwrap_or(1);
    let mut header = vec!["drive".to_owned(), "response".to_owned()];
    header.extend((0..degree).map(|k| format!("a{k}")));
    header.push("residual rms".to_owned());
    let mut rows = Vec::new();
    for (i, row) in q.terms.iter().enumerate() {
        for (j, p) in row.iter().enumerate() {
            let Some(p) = p else { continue };
            let mut cells = vec![drive_names[i].clone(), response_names[j].clone()];
            cells.extend((0..degree).map(|k| p.coefficients.get(k).map_or(String::new(), |a| format!("{a:.4e}"))));
            cells.push(if j == 0 { format!("{:.3e}", q.residual_rms[i]) } else { String::new() });
            rows.push(cells);
        }
    }
    let width = header.len();
    rows.extend(scores.map(|mut s| {
        s.resize(width, String::new());
        s
    }));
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
