//! `unsafe` stays in the FFI modules: a scan of the workspace's Rust sources.
//!
//! The compiler enforces `#![deny(unsafe_code)]` in every crate it is set on, with
//! `#[allow(unsafe_code)]` on the FFI modules. This test makes sure the rule stays in place:
//! every workspace crate root denies unsafe code, every allow is on a listed FFI module, and the
//! word `unsafe` (outside comments and strings) appears in listed files only, test crates
//! included (which the crate roots' attribute does not cover).

use std::path::{Path, PathBuf};

/// Where `unsafe` may appear, with the reason. `*` stands for one path component.
const ALLOWED: &[(&str, &str)] = &[
    ("fmu/fmi2-types/src/lib.rs", "the FMI function-pointer types are `unsafe extern \"C\" fn`"),
    ("fmu/fmi3-types/src/lib.rs", "the FMI 3.0 function-pointer types are `unsafe extern \"C\" fn`"),
    ("fmu/export/src/lib.rs", "the text of export_fmu!, whose generated module allows it"),
    ("fmu/export/src/abi.rs", "the exported C ABI: raw pointers from the importer"),
    ("fmu/export/src/abi3.rs", "the exported FMI 3.0 C ABI: raw pointers from the importer"),
    ("fmu/export/src/export3.rs", "the text of export_fmi3!, whose generated module allows it"),
    ("fmu/export/src/logger.rs", "calls the importer's logger callback"),
    ("fmu/pack/src/library.rs", "loads a built plant library to read its description"),
    ("runner/rig/src/fmu/binding.rs", "loads a vendor library and resolves its functions"),
    ("runner/rig/src/fmu/binding3.rs", "loads a vendor FMI 3.0 library and resolves its functions"),
    ("runner/rig/src/fmu/callbacks.rs", "the callbacks an FMU calls, and the C logger shim"),
    ("runner/rig/src/fmu/instance.rs", "calls the FMU's functions"),
    ("runner/rig/src/fmu/inflight.rs", "maps the isolated host's shared status page (mmap)"),
    ("runner/rig/src/fmu/host_os.rs", "the isolated host's system calls: dup2, poll, signal, _exit"),
    ("runner/rig/src/fmu/cleanup.rs", "atexit hook and kill(2) of host processes"),
    ("fmu/testkit/importer.rs", "tests: an in-process importer calling the exported functions"),
    ("fmu/testkit/importer3.rs", "tests: an in-process FMI 3.0 importer calling the exported functions"),
    ("fmu/*/tests/abi.rs", "tests: a plant's exported C ABI"),
    ("fmu/*/tests/abi3.rs", "tests: a plant's exported FMI 3.0 C ABI"),
    ("fmu/export/tests/plant_contract.rs", "tests: the exporter's C ABI"),
    ("fmu/export/tests/plant_contract3.rs", "tests: the exporter's FMI 3.0 C ABI"),
    ("runner/study/tests/study/pythonfmu.rs", "tests: loads libpython for pythonfmu FMUs"),
    ("runner/cli/tests/cli/cli_interrupt.rs", "tests: kill(2) sends SIGINT and SIGTERM to a running study"),
];

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("runner/<crate>/ is inside the workspace")
        .to_path_buf()
}

fn relative(path: &Path) -> String {
    path.strip_prefix(workspace()).expect("inside the workspace").to_string_lossy().replace('\\', "/")
}

fn allowed(rel: &str) -> bool {
    ALLOWED.iter().any(|(pattern, _)| {
        let (p, r): (Vec<&str>, Vec<&str>) = (pattern.split('/').collect(), rel.split('/').collect());
        p.len() == r.len() && p.iter().zip(&r).all(|(a, b)| *a == "*" || a == b)
    })
}

/// Every `.rs` file of the workspace, outside build output and tool directories.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display())) {
        let path = entry.expect("directory entry").path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if path.is_dir() {
            if !(name.starts_with('.') || name == "target" || name == "out" || name == "node_modules") {
                rust_files(&path, out);
            }
        } else if name.ends_with(".rs") {
            out.push(path);
        }
    }
}

/// The source with comments and the contents of string and char literals blanked out (newlines
/// kept, so line numbers stay right).
fn code_only(source: &str) -> String {
    let c: Vec<char> = source.chars().collect();
    let mut out = String::with_capacity(source.len());
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
        } else if c[i] == 'r' && (i == 0 || !ident(c[i - 1]) || c[i - 1] == 'b') && matches!(next, Some('"' | '#')) {
            // raw string r"…" or r#"…"#
            let mut j = i + 1;
            while c.get(j) == Some(&'#') {
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            let hashes = j - i - 1;
            out.extend(std::iter::repeat_n(' ', j + 1 - i));
            i = j + 1;
            while i < c.len() && !(c[i] == '"' && (0..hashes).all(|k| c.get(i + 1 + k) == Some(&'#'))) {
                out.push(blank(c[i]));
                i += 1;
            }
            out.extend(std::iter::repeat_n(' ', hashes + 1));
            i += hashes + 1;
        } else if c[i] == '"' {
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c[i] == '\'' && (next == Some('\\') || c.get(i + 2) == Some(&'\'')) {
            // a char literal; otherwise a lifetime, which is code
            let end = if next == Some('\\') {
                (i + 3..c.len()).find(|&k| c[k] == '\'').unwrap_or(c.len() - 1)
            } else {
                i + 2
            };
            out.extend(std::iter::repeat_n(' ', end + 1 - i));
            i = end + 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Line numbers (1-based) where `word` stands as a whole word in `code`.
fn word_lines(code: &str, word: &str) -> Vec<usize> {
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    code.lines()
        .enumerate()
        .filter(|(_, line)| {
            line.match_indices(word).any(|(at, _)| {
                !line[..at].chars().next_back().is_some_and(ident)
                    && !line[at + word.len()..].chars().next().is_some_and(ident)
            })
        })
        .map(|(n, _)| n + 1)
        .collect()
}

/// The file a `mod name;` declared in `file` refers to.
fn module_file(file: &Path, name: &str) -> PathBuf {
    let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    let dir = if matches!(stem, "mod" | "lib" | "main") {
        file.parent().expect("a file has a parent").to_path_buf()
    } else {
        file.with_extension("")
    };
    let flat = dir.join(format!("{name}.rs"));
    if flat.exists() { flat } else { dir.join(name).join("mod.rs") }
}

#[test]
fn unsafe_appears_only_in_the_listed_ffi_files() {
    let mut files = Vec::new();
    rust_files(&workspace(), &mut files);
    assert!(files.len() > 100, "the scan found only {} Rust files", files.len());
    let mut offending = Vec::new();
    for file in &files {
        let rel = relative(file);
        if allowed(&rel) {
            continue;
        }
        let code = code_only(&std::fs::read_to_string(file).expect("readable source"));
        for line in word_lines(&code, "unsafe") {
            offending.push(format!("{rel}:{line}"));
        }
    }
    assert!(
        offending.is_empty(),
        "`unsafe` outside the FFI modules (move it into one, or list the file in ALLOWED with the reason): {}",
        offending.join(", ")
    );
}

#[test]
fn every_allow_is_on_a_listed_ffi_module() {
    let mut files = Vec::new();
    rust_files(&workspace(), &mut files);
    let mut misplaced = Vec::new();
    for file in &files {
        let code = code_only(&std::fs::read_to_string(file).expect("readable source"));
        let lines: Vec<&str> = code.lines().collect();
        for (n, line) in lines.iter().enumerate() {
            if !line.contains("allow(unsafe_code)") {
                continue;
            }
            // the item it applies to: the next line that is not another attribute
            let item = lines[n + 1..].iter().map(|l| l.trim()).find(|l| !l.is_empty() && !l.starts_with("#["));
            let declared = item.and_then(|l| l.trim_start_matches("pub ").strip_prefix("mod ")?.strip_suffix(';'));
            let target = match declared {
                Some(name) => module_file(file, name.trim()),
                None => file.clone(),
            };
            if !allowed(&relative(&target)) {
                misplaced.push(format!("{}:{} ({})", relative(file), n + 1, relative(&target)));
            }
        }
    }
    assert!(misplaced.is_empty(), "allow(unsafe_code) on modules that are not listed FFI modules: {misplaced:?}");
}

#[test]
fn every_workspace_crate_root_denies_unsafe_code() {
    let manifest = std::fs::read_to_string(workspace().join("Cargo.toml")).expect("workspace Cargo.toml");
    let members = manifest
        .lines()
        .find_map(|l| l.trim().strip_prefix("members = ["))
        .expect("a one-line members list")
        .trim_end_matches(']')
        .split(',')
        .map(|m| m.trim().trim_matches('"').to_owned())
        .filter(|m| !m.is_empty())
        .collect::<Vec<_>>();
    assert!(members.len() >= 8, "members: {members:?}");
    let mut missing = Vec::new();
    for member in &members {
        let roots: Vec<PathBuf> = ["src/lib.rs", "src/main.rs"]
            .iter()
            .map(|r| workspace().join(member).join(r))
            .filter(|p| p.exists())
            .collect();
        assert!(!roots.is_empty(), "{member} has neither src/lib.rs nor src/main.rs");
        for root in roots {
            let code = code_only(&std::fs::read_to_string(&root).expect("readable source"));
            if !code.lines().any(|l| l.trim() == "#![deny(unsafe_code)]") {
                missing.push(relative(&root));
            }
        }
    }
    assert!(missing.is_empty(), "crate roots without #![deny(unsafe_code)]: {missing:?}");
}

#[test]
fn the_scanner_sees_code_and_not_comments_or_strings() {
    let source = "// unsafe in a comment\n/* unsafe /* nested */ unsafe */ let s = \"unsafe\";\n\
                  let r = r#\"unsafe \"quoted\"\"#; let c = '\"'; fn f<'a>(x: &'a u8) {}\n\
                  unsafe { g() }\nlet not_unsafe_word = 1;\n";
    let code = code_only(source);
    assert_eq!(code.lines().count(), source.lines().count());
    assert_eq!(word_lines(&code, "unsafe"), [4]);
    assert!(code.contains("fn f<'a>(x: &'a u8)"));
}
