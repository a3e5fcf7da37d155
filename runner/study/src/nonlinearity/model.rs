//! A nonlinearity model q(y; θ): a rhai script compiled once and evaluated over whole vectors.
//!
//! Script convention (see `scripts/nonlinearity/README.md`):
//! - `fn params()` returns a map from parameter names to initial values. θ is ordered by name in
//!   natural order (`a2` before `a10`).
//! - Either `fn basis(y)`, returning an array with one value per parameter, for models linear in
//!   θ (q = Σ θ_k basis_k(y)), optionally with `fn dbasis(y)` (the derivatives of the basis);
//! - or `fn q(y, p)`, with `p` the read-only map of parameter values, optionally with `fn dq(y, p)`.
//! - Both forms may be given; they must agree (checked at load time). `q` is then used for
//!   evaluation and `basis` for fitting.
//! - Constants the caller passes (for example `degree`) are visible in every function by name.
//!   Top-level statements are never run.

use std::cmp::Ordering;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use rhai::{AST, CallFnOptions, Dynamic, Engine, FuncArgs, Map, Scope};

use super::sandbox;
use crate::error::{Error, Result};

/// q′(y) over a vector, and whether it came from finite differences (the model has no
/// derivative function): callers report that to the user.
#[derive(Clone, Debug, PartialEq)]
pub struct Derivative {
    pub values: Vec<f64>,
    pub numerical: bool,
}

/// A compiled nonlinearity model.
pub struct Model {
    engine: Engine,
    ast: AST,
    constants: Scope<'static>,
    origin: PathBuf,
    source: String,
    names: Vec<String>,
    initial: Vec<f64>,
    has_basis: bool,
    has_dbasis: bool,
    has_q: bool,
    has_dq: bool,
}

/// Natural order: digit runs compare as numbers, so `a2 < a10`.
fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut a, mut b) = (a, b);
    loop {
        match (a.chars().next(), b.chars().next()) {
            (None, None) => return Ordering::Equal,
            (None, _) => return Ordering::Less,
            (_, None) => return Ordering::Greater,
            (Some(x), Some(y)) if x.is_ascii_digit() && y.is_ascii_digit() => {
                let da = a.find(|c: char| !c.is_ascii_digit()).unwrap_or(a.len());
                let db = b.find(|c: char| !c.is_ascii_digit()).unwrap_or(b.len());
                let (na, nb) = (a[..da].trim_start_matches('0'), b[..db].trim_start_matches('0'));
                let ord = na.len().cmp(&nb.len()).then_with(|| na.cmp(nb)).then_with(|| da.cmp(&db));
                if ord != Ordering::Equal {
                    return ord;
                }
                (a, b) = (&a[da..], &b[db..]);
            }
            (Some(x), Some(y)) => {
                if x != y {
                    return x.cmp(&y);
                }
                (a, b) = (&a[x.len_utf8()..], &b[y.len_utf8()..]);
            }
        }
    }
}

/// Central-difference step for q′ at y: relative to |y|, with a floor tied to the record's scale.
fn difference_step(y: f64, scale: f64) -> f64 {
    // ε^(1/3) balances truncation (h²) against rounding (ε/h) for central differences.
    const CBRT_EPS: f64 = 6.055e-6;
    CBRT_EPS * y.abs().max(scale)
}

impl Model {
    /// Reads and compiles a model script. `constants` become read-only variables visible in every
    /// model function (for example `("degree", 5_i64.into())`).
    pub fn load(path: impl AsRef<Path>, constants: &[(&str, Dynamic)]) -> Result<Model> {
        let path = path.as_ref();
        let source = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Model::compile(&source, path, constants)
    }

    /// Compiles a model from source; `origin` names it in error messages.
    pub fn compile(source: &str, origin: impl AsRef<Path>, constants: &[(&str, Dynamic)]) -> Result<Model> {
        let origin = origin.as_ref().to_path_buf();
        let engine = sandbox::engine();
        let ast = engine.compile(source).map_err(|e| sandbox::syntax(&origin, source, &e))?;
        let arity = |name: &str| ast.iter_functions().find(|f| f.name == name).map(|f| f.params.len());
        let defines = |name: &str, n: usize| -> Result<bool> {
            match arity(name) {
                None => Ok(false),
                Some(k) if k == n => Ok(true),
                Some(k) => Err(Error::Config {
                    path: origin.clone(),
                    line: None,
                    column: None,
                    message: format!("`fn {name}` must take {n} argument(s), it takes {k}"),
                }),
            }
        };
        let bad = |message: String| Error::Config { path: origin.clone(), line: None, column: None, message };
        if !defines("params", 0)? {
            return Err(bad(
                "a nonlinearity model must define `fn params()` returning a map of parameter names to initial values"
                    .into(),
            ));
        }
        let (has_basis, has_dbasis, has_q, has_dq) =
            (defines("basis", 1)?, defines("dbasis", 1)?, defines("q", 2)?, defines("dq", 2)?);
        if !has_basis && !has_q {
            return Err(bad(
                "a nonlinearity model must define `fn basis(y)` (linear in its parameters) or `fn q(y, p)`".into(),
            ));
        }
        if has_dbasis && !has_basis {
            return Err(bad("`fn dbasis(y)` needs `fn basis(y)`".into()));
        }
        if has_dq && !has_q {
            return Err(bad("`fn dq(y, p)` needs `fn q(y, p)`".into()));
        }
        let mut scope = Scope::new();
        for (name, value) in constants {
            if name.is_empty()
                || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                || name.starts_with(|c: char| c.is_ascii_digit())
            {
                return Err(Error::invalid(format!("model constant name '{name}' is not an identifier")));
            }
            scope.push_constant_dynamic(name.to_string(), value.clone());
        }
        let mut model = Model {
            engine,
            ast,
            constants: scope,
            origin,
            source: source.to_owned(),
            names: Vec::new(),
            initial: Vec::new(),
            has_basis,
            has_dbasis,
            has_q,
            has_dq,
        };
        model.read_params()?;
        if has_basis && has_q {
            model.check_forms_agree()?;
        }
        Ok(model)
    }

    fn error(&self, message: String) -> Error {
        Error::Config { path: self.origin.clone(), line: None, column: None, message }
    }

    fn call(&self, scope: &mut Scope<'static>, name: &str, args: impl FuncArgs) -> Result<Dynamic> {
        let options = CallFnOptions::new().eval_ast(false).rewind_scope(true);
        self.engine
            .call_fn_with_options::<Dynamic>(options, scope, &self.ast, name, args)
            .map_err(|e| sandbox::runtime(&self.origin, &self.source, e, &format!("in `{name}`")))
    }

    fn number(&self, d: &Dynamic, what: &str) -> Result<f64> {
        d.as_float()
            .or_else(|_| d.as_int().map(|i| i as f64))
            .map_err(|_| self.error(format!("{what} must be a number, got {}", d.type_name())))
    }

    fn read_params(&mut self) -> Result<()> {
        let mut scope = self.constants.clone();
        let map = self.call(&mut scope, "params", ())?.try_cast::<Map>().ok_or_else(|| {
            self.error("`fn params()` must return a map of parameter names to initial values, like #{ a0: 0.0 }".into())
        })?;
        if map.is_empty() {
            return Err(self.error("`fn params()` returned no parameters".into()));
        }
        let mut entries: Vec<(String, f64)> = Vec::with_capacity(map.len());
        for (name, value) in &map {
            let v = self.number(value, &format!("initial value of parameter '{name}'"))?;
            if !v.is_finite() {
                return Err(self.error(format!("initial value of parameter '{name}' is not finite")));
            }
            entries.push((name.to_string(), v));
        }
        entries.sort_by(|a, b| natural_cmp(&a.0, &b.0));
        (self.names, self.initial) = entries.into_iter().unzip();
        Ok(())
    }

    /// With both `basis` and `q`, they must describe the same function (at a few points).
    fn check_forms_agree(&self) -> Result<()> {
        let theta: Vec<f64> = self.initial.iter().enumerate().map(|(k, t)| t + 0.5 + 0.25 * k as f64).collect();
        let y = [-0.7, 0.3, 1.1];
        let direct = self.q_direct(&y, &theta)?;
        let via_basis = self.q_basis(&y, &theta)?;
        for ((yi, a), b) in y.iter().zip(&direct).zip(&via_basis) {
            if (a - b).abs() > 1e-9 * (1.0 + a.abs()) {
                return Err(self.error(format!("`q` and `basis` disagree: at y = {yi}, q = {a} but Σ θ·basis = {b}")));
            }
        }
        Ok(())
    }

    /// Parameter names in θ order.
    pub fn parameter_names(&self) -> &[String] {
        &self.names
    }

    /// Initial parameter values from `params()`, in θ order.
    pub fn initial(&self) -> &[f64] {
        &self.initial
    }

    /// The script named in messages.
    pub fn origin(&self) -> &Path {
        &self.origin
    }

    /// True when the model declares basis functions: it is fitted by linear least squares.
    pub fn is_linear_in_parameters(&self) -> bool {
        self.has_basis
    }

    /// True when the model defines its derivative (`dq` or `dbasis`).
    pub fn has_derivative(&self) -> bool {
        self.has_dq || self.has_dbasis
    }

    fn check_theta(&self, theta: &[f64]) -> Result<()> {
        if theta.len() != self.names.len() {
            return Err(Error::invalid(format!(
                "model {} has {} parameters ({}), got {} values",
                self.origin.display(),
                self.names.len(),
                self.names.join(", "),
                theta.len()
            )));
        }
        Ok(())
    }

    /// θ as the map the script sees as `p`. Each sample gets its own copy (not a shared value),
    /// so a script that assigns to `p` cannot change θ for the samples after it.
    fn parameter_map(&self, theta: &[f64]) -> Dynamic {
        let map: Map =
            self.names.iter().zip(theta).map(|(n, t)| (n.as_str().into(), Dynamic::from_float(*t))).collect();
        Dynamic::from_map(map)
    }

    /// Calls a per-sample function returning a number, for every y.
    fn map_scalar(&self, name: &str, y: &[f64], p: &Dynamic) -> Result<Vec<f64>> {
        let mut scope = self.constants.clone();
        let what = format!("the value of `{name}`");
        y.iter()
            .map(|&yi| {
                let d = self.call(&mut scope, name, (yi, p.clone()))?;
                self.number(&d, &what)
            })
            .collect()
    }

    /// Calls a per-sample function returning one number per parameter, for every y; `f` gets
    /// the sample index and the values.
    fn map_basis(&self, name: &str, y: &[f64], mut f: impl FnMut(usize, &[f64])) -> Result<()> {
        let mut scope = self.constants.clone();
        let n = self.names.len();
        let mut row = vec![0.0; n];
        for (i, &yi) in y.iter().enumerate() {
            let arr = self
                .call(&mut scope, name, (yi,))?
                .into_array()
                .map_err(|t| self.error(format!("`fn {name}(y)` must return an array, got {t}")))?;
            if arr.len() != n {
                return Err(self.error(format!(
                    "`fn {name}(y)` returned {} values at y = {yi}; the model has {n} parameters ({})",
                    arr.len(),
                    self.names.join(", ")
                )));
            }
            for (r, d) in row.iter_mut().zip(&arr) {
                *r = self.number(d, &format!("an element of `{name}(y)`"))?;
            }
            f(i, &row);
        }
        Ok(())
    }

    fn q_direct(&self, y: &[f64], theta: &[f64]) -> Result<Vec<f64>> {
        self.map_scalar("q", y, &self.parameter_map(theta))
    }

    fn q_basis(&self, y: &[f64], theta: &[f64]) -> Result<Vec<f64>> {
        self.dot_basis("basis", y, theta)
    }

    fn dot_basis(&self, name: &str, y: &[f64], theta: &[f64]) -> Result<Vec<f64>> {
        let mut out = vec![0.0; y.len()];
        self.map_basis(name, y, |i, row| out[i] = row.iter().zip(theta).map(|(b, t)| b * t).sum())?;
        Ok(out)
    }

    /// q(y_i; θ) for every sample.
    pub fn q_vec(&self, y: &[f64], theta: &[f64]) -> Result<Vec<f64>> {
        self.check_theta(theta)?;
        if self.has_q { self.q_direct(y, theta) } else { self.q_basis(y, theta) }
    }

    /// q′(y_i; θ) for every sample: from `dq` or `dbasis` when defined, otherwise by central
    /// differences with a step relative to |y_i| (then `numerical` is set).
    pub fn dq_vec(&self, y: &[f64], theta: &[f64]) -> Result<Derivative> {
        self.check_theta(theta)?;
        if self.has_dq {
            return Ok(Derivative { values: self.map_scalar("dq", y, &self.parameter_map(theta))?, numerical: false });
        }
        if self.has_dbasis {
            return Ok(Derivative { values: self.dot_basis("dbasis", y, theta)?, numerical: false });
        }
        let scale = 1e-3 * y.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-9);
        let h: Vec<f64> = y.iter().map(|&v| difference_step(v, scale)).collect();
        let plus: Vec<f64> = y.iter().zip(&h).map(|(v, h)| v + h).collect();
        let minus: Vec<f64> = y.iter().zip(&h).map(|(v, h)| v - h).collect();
        let (qp, qm) = (self.q_vec(&plus, theta)?, self.q_vec(&minus, theta)?);
        let values =
            qp.iter().zip(&qm).zip(plus.iter().zip(&minus)).map(|((a, b), (p, m))| (a - b) / (p - m)).collect();
        Ok(Derivative { values, numerical: true })
    }

    /// The N × P matrix of basis values (row i: basis(y_i)). Only for models linear in θ.
    pub fn basis_matrix(&self, y: &[f64]) -> Result<DMatrix<f64>> {
        if !self.has_basis {
            return Err(Error::invalid(format!(
                "model {} defines no `fn basis(y)`: it is not linear in its parameters",
                self.origin.display()
            )));
        }
        let mut a = DMatrix::zeros(y.len(), self.names.len());
        self.map_basis("basis", y, |i, row| a.row_mut(i).copy_from_slice(row))?;
        Ok(a)
    }
}

#[cfg(test)]
mod tests {
    use super::{Model, natural_cmp};
    use crate::error::Error;
    use std::cmp::Ordering;

    const CUBIC: &str = "
        fn params() { #{ a0: 0.0, a1: 0.0, a2: 0.0, a3: 0.0 } }
        fn basis(y) { [1.0, y, y * y, y * y * y] }
    ";

    #[test]
    fn a_model_can_be_shared_between_threads() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<Model>();
    }

    #[test]
    fn natural_order_puts_a2_before_a10() {
        assert_eq!(natural_cmp("a2", "a10"), Ordering::Less);
        assert_eq!(natural_cmp("a10", "a9"), Ordering::Greater);
        assert_eq!(natural_cmp("k1", "k2"), Ordering::Less);
        assert_eq!(natural_cmp("f_max", "y_s"), Ordering::Less);
        let mut v = vec!["a10", "a1", "a0", "a2", "a11"];
        v.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(v, ["a0", "a1", "a2", "a10", "a11"]);
    }

    #[test]
    fn basis_model_evaluates_and_differentiates_numerically() {
        let m = Model::compile(CUBIC, "cubic.rhai", &[]).unwrap();
        assert_eq!(m.parameter_names(), ["a0", "a1", "a2", "a3"]);
        assert!(m.is_linear_in_parameters() && !m.has_derivative());
        let theta = [0.1, -0.2, 0.3, 0.4];
        let y = [-2.0, -0.5, 0.0, 0.25, 1.5];
        let q = m.q_vec(&y, &theta).unwrap();
        let d = m.dq_vec(&y, &theta).unwrap();
        assert!(d.numerical);
        for ((yi, qi), di) in y.iter().zip(&q).zip(&d.values) {
            let exact = 0.1 - 0.2 * yi + 0.3 * yi * yi + 0.4 * yi.powi(3);
            let dexact = -0.2 + 0.6 * yi + 1.2 * yi * yi;
            assert!((qi - exact).abs() < 1e-14, "q({yi}) = {qi}, expected {exact}");
            assert!((di - dexact).abs() < 1e-8, "q'({yi}) = {di}, expected {dexact}");
        }
    }

    #[test]
    fn constants_reach_the_functions() {
        let src = "
            fn params() { let m = #{}; for k in 0..=degree { m[`a${k}`] = 0.0; } m }
            fn basis(y) { let b = []; let t = 1.0; for k in 0..=degree { b.push(t); t *= y; } b }
        ";
        let m = Model::compile(src, "poly.rhai", &[("degree", 11_i64.into())]).unwrap();
        assert_eq!(m.parameter_names().len(), 12);
        assert_eq!(m.parameter_names()[10], "a10");
        let mut theta = vec![0.0; 12];
        theta[10] = 1.0;
        assert_eq!(m.q_vec(&[2.0], &theta).unwrap(), [1024.0]);
    }

    #[test]
    fn explicit_model_with_derivative() {
        let src = "
            fn params() { #{ f_max: 1.0, y_s: 1.0 } }
            fn q(y, p) { p.f_max * tanh(y / p.y_s) }
            fn dq(y, p) { let t = tanh(y / p.y_s); p.f_max / p.y_s * (1.0 - t * t) }
        ";
        let m = Model::compile(src, "tanh.rhai", &[]).unwrap();
        assert!(!m.is_linear_in_parameters() && m.has_derivative());
        let d = m.dq_vec(&[0.0, 1.0], &[2.0, 0.5]).unwrap();
        assert!(!d.numerical);
        assert!((d.values[0] - 4.0).abs() < 1e-15);
        assert!(m.basis_matrix(&[1.0]).is_err());
    }

    #[test]
    fn assigning_to_p_does_not_leak_into_later_samples() {
        let src = "
            fn params() { #{ a: 1.0 } }
            fn q(y, p) { p.a += 1.0; p.a * y }
        ";
        let m = Model::compile(src, "mut.rhai", &[]).unwrap();
        assert_eq!(m.q_vec(&[1.0, 2.0, 3.0], &[1.0]).unwrap(), [2.0, 4.0, 6.0]);
    }

    #[test]
    fn disagreeing_forms_are_refused() {
        let src = "
            fn params() { #{ a: 0.0, b: 0.0 } }
            fn basis(y) { [1.0, y] }
            fn q(y, p) { p.a + 2.0 * p.b * y }
        ";
        let e = Model::compile(src, "bad.rhai", &[]).err().unwrap().to_string();
        assert!(e.contains("disagree"), "{e}");
    }

    #[test]
    fn wrong_basis_length_names_the_model() {
        let src = "fn params() { #{ a: 0.0, b: 0.0 } }\nfn basis(y) { [1.0] }";
        let m = Model::compile(src, "short.rhai", &[]).unwrap();
        let e = m.q_vec(&[1.0], &[1.0, 1.0]).unwrap_err().to_string();
        assert!(e.contains("short.rhai") && e.contains("returned 1 values"), "{e}");
        let e = m.q_vec(&[1.0], &[1.0]).unwrap_err().to_string();
        assert!(e.contains("has 2 parameters"), "{e}");
    }

    #[test]
    fn syntax_error_has_file_line_column_and_caret() {
        let src = "fn params() { #{ a: 0.0 } }\nfn q(y, p) {\n    y * * p.a\n}";
        match Model::compile(src, "broken.rhai", &[]) {
            Err(Error::Config { path, line, column, message }) => {
                assert_eq!(path.to_str(), Some("broken.rhai"));
                assert_eq!(line, Some(3));
                assert!(column.is_some());
                assert!(message.contains("y * * p.a") && message.contains('^'), "{message}");
            }
            other => panic!("expected a located error, got {:?}", other.err()),
        }
    }

    #[test]
    fn runtime_error_has_the_line() {
        let src = "fn params() { #{ a: 0.0 } }\nfn q(y, p) {\n    y + p.nope.x\n}";
        let m = Model::compile(src, "rt.rhai", &[]).unwrap();
        let e = m.q_vec(&[1.0], &[0.0]).unwrap_err().to_string();
        assert!(e.starts_with("rt.rhai:3:"), "{e}");
    }

    #[test]
    fn infinite_loop_is_stopped_with_a_clear_error() {
        let src = "fn params() { #{ a: 0.0 } }\nfn q(y, p) { loop { y += 1.0; } }";
        let m = Model::compile(src, "loop.rhai", &[]).unwrap();
        let e = m.q_vec(&[1.0], &[0.0]).unwrap_err().to_string();
        assert!(e.contains("loop.rhai") && e.contains("exceeded 100000 operations"), "{e}");
    }

    #[test]
    fn missing_functions_are_explained() {
        let e = Model::compile("fn q(y, p) { y }", "np.rhai", &[]).err().unwrap().to_string();
        assert!(e.contains("fn params()"), "{e}");
        let e = Model::compile("fn params() { #{ a: 1.0 } }", "nq.rhai", &[]).err().unwrap().to_string();
        assert!(e.contains("fn basis(y)") && e.contains("fn q(y, p)"), "{e}");
        let e = Model::compile("fn params() { #{ a: 1.0 } }\nfn q(y) { y }", "ar.rhai", &[]).err().unwrap().to_string();
        assert!(e.contains("must take 2"), "{e}");
    }

    #[test]
    fn import_is_not_available() {
        let src = "fn params() { #{ a: 0.0 } }\nfn q(y, p) { import \"os\" as os; y }";
        let m = Model::compile(src, "imp.rhai", &[]).unwrap();
        assert!(m.q_vec(&[1.0], &[0.0]).is_err());
    }
}
