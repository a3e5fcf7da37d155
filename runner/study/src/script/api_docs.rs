//! scripts/README.md documents every function the script API registers, with its arguments, and
//! nothing that is not registered: checked both ways against the engine, so the two cannot drift.
//!
//! What the README's reader sees as the reference is what is checked:
//! - the signatures in bold, `**`name(a, b)`, `name(a, b, c)`**`, where `[, c]` marks an
//!   optional last argument;
//! - each row of the Types table: its fields `name`, methods `name(a)`, indexing `s[i]` and
//!   operators `a + b`, bound to the row's type.
//!
//! `to_string` and `to_debug` (what `print` shows, as the README says once) count as documented
//! for every type of the table. The check is of names and numbers of arguments; what an option
//! map may hold is checked by each function at run time.

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Arc;

use super::api;
use super::context::Context;

/// A registered function: its name and the type names of its parameters.
#[derive(Debug)]
struct Registered {
    name: String,
    params: Vec<String>,
}

impl Registered {
    /// The type a method, field or indexer is called on (the first parameter).
    fn receiver(&self) -> Option<&str> {
        self.params.first().map(|p| p.trim_start_matches("&mut ").trim())
    }
}

/// What the README documents.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Documented {
    Function { name: String, arity: usize },
    Method { ty: String, name: String, arity: usize },
    Field { ty: String, name: String },
    Indexer { ty: String },
    Operator { ty: String, op: String },
}

/// Splits `s` at the commas that are not inside brackets, braces or parentheses.
fn top_level_split(s: &str) -> Vec<&str> {
    let (mut depth, mut start, mut parts) = (0i32, 0, Vec::new());
    for (i, c) in s.char_indices() {
        match c {
            '(' | '[' | '{' | '<' => depth += 1,
            ')' | ']' | '}' | '>' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&s[start..]);
    parts.into_iter().filter(|p| !p.trim().is_empty()).collect()
}

/// The index of the bracket that closes the one at `open`.
fn closing(s: &str, open: usize) -> Option<usize> {
    let mut depth = 0;
    for (i, c) in s[open..].char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(open + i);
                }
            }
            _ => {}
        }
    }
    None
}

/// The numbers of arguments a documented parameter list allows: `a, b [, c]` gives 2 and 3.
fn arities(params: &str) -> Vec<usize> {
    let optional = params.char_indices().find(|&(i, c)| c == '[' && params[i + 1..].trim_start().starts_with(','));
    let Some((open, _)) = optional else { return vec![top_level_split(params).len()] };
    let close = closing(params, open).unwrap_or_else(|| panic!("unclosed '[' in ({params})"));
    let required = top_level_split(&params[..open]).len();
    let inner = params[open + 1..close].trim_start().trim_start_matches(',');
    std::iter::once(required).chain(arities(inner).into_iter().map(|k| required + k)).collect()
}

/// `name(params)` as (name, params), or None.
fn call(text: &str) -> Option<(&str, &str)> {
    let open = text.find('(')?;
    let name = &text[..open];
    let ident = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    (ident && closing(text, open)? == text.len() - 1).then(|| (name, &text[open + 1..text.len() - 1]))
}

fn code_spans(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// Reads the documented API out of scripts/README.md: the entries and the Types table's types.
fn documented(readme: &str) -> (BTreeSet<Documented>, BTreeSet<String>) {
    let (mut docs, mut types) = (BTreeSet::new(), BTreeSet::new());
    // bold signatures
    for bold in readme.split("**").skip(1).step_by(2) {
        for span in code_spans(bold) {
            let (name, params) = call(span).unwrap_or_else(|| panic!("bold `{span}` is not a signature name(args)"));
            for arity in arities(params) {
                docs.insert(Documented::Function { name: name.into(), arity });
            }
        }
    }
    // the Types table: | `Type` | what | members |
    let section = readme.split("\n## Types\n").nth(1).expect("a '## Types' section");
    for row in section.lines().skip_while(|l| !l.starts_with('|')).take_while(|l| l.starts_with('|')) {
        let cells: Vec<&str> = row.split('|').collect();
        let Some(ty) = cells.get(1).and_then(|c| code_spans(c).first().copied()) else { continue };
        let ty = ty.to_owned();
        types.insert(ty.clone());
        for member in code_spans(cells.get(3).copied().unwrap_or_default()) {
            let words: Vec<&str> = member.split_whitespace().collect();
            let ident = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            let entry = if ident(member) {
                Documented::Field { ty: ty.clone(), name: member.into() }
            } else if let Some((name, params)) = call(member) {
                let arity = arities(params);
                assert_eq!(arity.len(), 1, "method `{member}` of {ty}: optional arguments are not supported here");
                Documented::Method { ty: ty.clone(), name: name.into(), arity: arity[0] }
            } else if member.ends_with(']') && member.find('[').is_some_and(|i| ident(&member[..i])) {
                Documented::Indexer { ty: ty.clone() }
            } else if words.len() == 3 && ident(words[0]) && ident(words[2]) {
                Documented::Operator { ty: ty.clone(), op: words[1].into() }
            } else {
                continue; // a value's shape, such as `[lo, hi]` or `#{re, im}`
            };
            docs.insert(entry);
        }
    }
    (docs, types)
}

impl std::fmt::Display for Documented {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Documented::Function { name, arity } => write!(f, "{name}() with {arity} arguments"),
            Documented::Method { ty, name, arity } => write!(f, "{ty} method {name}() with {arity} arguments"),
            Documented::Field { ty, name } => write!(f, "{ty} field {name}"),
            Documented::Indexer { ty } => write!(f, "{ty} indexing"),
            Documented::Operator { ty, op } => write!(f, "{ty} operator {op}"),
        }
    }
}

/// Every function the script API registers, from the engine's metadata.
fn registered() -> Vec<Registered> {
    let ctx =
        Arc::new(Context::new(std::env::temp_dir(), Path::new(".").into(), Vec::new(), false, Default::default()));
    let mut engine = rhai::Engine::new_raw();
    api::register(&mut engine, &ctx);
    engine
        .gen_fn_signatures(false)
        .iter()
        .map(|signature| {
            // name(_: Type, _: Type) -> Return
            let open = signature.find('(').expect("a signature has a parameter list");
            let close = closing(signature, open).expect("a closed parameter list");
            let params = top_level_split(&signature[open + 1..close])
                .iter()
                .map(|p| p.split_once(':').map_or(*p, |(_, ty)| ty).trim().to_owned())
                .collect();
            Registered { name: signature[..open].to_owned(), params }
        })
        .collect()
}

/// Whether `f` is covered by the documentation, and how it should be documented otherwise.
fn covered(f: &Registered, docs: &BTreeSet<Documented>, types: &BTreeSet<String>) -> Result<(), String> {
    let ty = f.receiver().unwrap_or_default().to_owned();
    let found = if let Some(name) = f.name.strip_prefix("get$").or_else(|| f.name.strip_prefix("set$")) {
        docs.contains(&Documented::Field { ty: ty.clone(), name: name.into() })
    } else if f.name.starts_with("index$") {
        docs.contains(&Documented::Indexer { ty: ty.clone() })
    } else if matches!(f.name.as_str(), "to_string" | "to_debug") {
        types.contains(&ty)
    } else if !f.name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        f.params.iter().any(|p| {
            docs.contains(&Documented::Operator { ty: p.trim_start_matches("&mut ").into(), op: f.name.clone() })
        })
    } else {
        docs.contains(&Documented::Function { name: f.name.clone(), arity: f.params.len() })
            || !f.params.is_empty()
                && docs.contains(&Documented::Method { ty, name: f.name.clone(), arity: f.params.len() - 1 })
    };
    if found { Ok(()) } else { Err(format!("{}({})", f.name, f.params.join(", "))) }
}

/// Whether a documented entry is registered.
fn exists(d: &Documented, api: &[Registered]) -> bool {
    api.iter().any(|f| match d {
        Documented::Function { name, arity } => f.name == *name && f.params.len() == *arity,
        Documented::Method { ty, name, arity } => {
            f.name == *name && f.params.len() == arity + 1 && f.receiver() == Some(ty)
        }
        Documented::Field { ty, name } => f.name == format!("get${name}") && f.receiver() == Some(ty),
        Documented::Indexer { ty } => f.name == "index$get$" && f.receiver() == Some(ty),
        Documented::Operator { ty, op } => {
            f.name == *op && f.params.iter().any(|p| p.trim_start_matches("&mut ") == ty)
        }
    })
}

fn readme() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/README.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_registered_function_is_documented() {
    let (docs, types) = documented(&readme());
    let api = registered();
    assert!(api.len() > 50, "only {} registered functions: is the API registered?", api.len());
    let missing: Vec<String> = api.iter().filter_map(|f| covered(f, &docs, &types).err()).collect();
    assert!(
        missing.is_empty(),
        "registered but not documented in scripts/README.md (add a bold signature, or a member in the Types table): {missing:#?}"
    );
}

#[test]
fn every_documented_function_is_registered_with_those_arguments() {
    let (docs, types) = documented(&readme());
    assert!(docs.len() > 50, "only {} documented entries were read from scripts/README.md", docs.len());
    let api = registered();
    let stale: Vec<String> = docs.iter().filter(|d| !exists(d, &api)).map(ToString::to_string).collect();
    assert!(stale.is_empty(), "documented in scripts/README.md but not registered (as written): {stale:#?}");
    for ty in types {
        let used = api.iter().any(|f| f.params.iter().any(|p| p.trim_start_matches("&mut ") == ty));
        assert!(used, "type {ty} of the Types table is not a parameter of any registered function");
    }
}

#[test]
fn the_reader_understands_the_notation() {
    assert_eq!(arities("rig, target, strategy"), [3]);
    assert_eq!(arities("frf_matrix [, #{ cutoff }]"), [1, 2]);
    assert_eq!(arities(""), [0]);
    assert_eq!(arities("a [, b [, c]]"), [1, 2, 3]);
    let (docs, types) = documented(
        "**`f(a, b)`, `g()`** text **`h(x [, o])`**\n## Types\n\n| type | what | members |\n| --- | --- | --- |\n\
         | `Sig` | one | `len`, `at(f)` → `#{re, im}`, `band` (`[lo, hi]` or `()`), `s[i]`, `a + b` |\n\n",
    );
    let f = |name: &str, arity| Documented::Function { name: name.into(), arity };
    let sig = || "Sig".to_owned();
    let expected = BTreeSet::from([
        f("f", 2),
        f("g", 0),
        f("h", 1),
        f("h", 2),
        Documented::Field { ty: sig(), name: "len".into() },
        Documented::Field { ty: sig(), name: "band".into() },
        Documented::Method { ty: sig(), name: "at".into(), arity: 1 },
        Documented::Indexer { ty: sig() },
        Documented::Operator { ty: sig(), op: "+".into() },
    ]);
    assert_eq!(docs, expected);
    assert_eq!(types, BTreeSet::from([sig()]));
}
