//! The `FILL_IN` marker that `runner init` leaves where only the user knows the value: a rig
//! file that still has one is refused, naming every field, before it is used for anything.

use std::path::Path;

use serde_yaml::Value;

use crate::error::{Error, Result};

pub const MARKER: &str = "FILL_IN";

/// Refuses `text` (the rig file at `path`) if any value is the marker; a file that is not
/// valid YAML is left to the schema parser, which reports the syntax error.
pub fn refuse_markers(path: &Path, text: &str) -> Result<()> {
    let Ok(doc) = serde_yaml::from_str::<Value>(text) else {
        return Ok(());
    };
    let mut fields = Vec::new();
    collect(&doc, String::new(), &mut fields);
    if fields.is_empty() {
        return Ok(());
    }
    // the first marker outside a comment, for the line number
    let line = text.lines().position(|l| l.split('#').next().is_some_and(|code| code.contains(MARKER))).map(|i| i + 1);
    Err(Error::Config {
        path: path.to_owned(),
        line,
        column: None,
        message: format!(
            "{} still {} {MARKER}: {} (left by `runner init` for you to fill in; the rig cannot be used until then)",
            if fields.len() == 1 { "this field" } else { "these fields" },
            if fields.len() == 1 { "says" } else { "say" },
            fields.join(", ")
        ),
    })
}

/// The path of every marker below `value`: `sample_rate`, `drive 'x' limits.peak`.
fn collect(value: &Value, path: String, out: &mut Vec<String>) {
    match value {
        Value::String(s) if s.trim() == MARKER => {
            out.push(if path.is_empty() { "(the whole file)".into() } else { path })
        }
        Value::Mapping(map) => {
            for (key, v) in map {
                let key = match key {
                    Value::String(k) => k.clone(),
                    other => serde_yaml::to_string(other).unwrap_or_default().trim().to_owned(),
                };
                let sub = if path.is_empty() {
                    key
                } else if path.ends_with('\'') {
                    format!("{path} {key}")
                } else {
                    format!("{path}.{key}")
                };
                collect(v, sub, out);
            }
        }
        Value::Sequence(items) => {
            for (i, item) in items.iter().enumerate() {
                let label = match item.get("name") {
                    Some(Value::String(name)) => format!("{path} '{name}'"),
                    _ => format!("{path}[{i}]"),
                };
                collect(item, label, out);
            }
        }
        Value::Tagged(t) => collect(&t.value, path, out),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_every_marker_with_the_first_line() {
        let text = "fmu: a.fmu\n# FILL_IN in a comment does not count\nsample_rate: FILL_IN\nrecord_length: 64\ndrive:\n  - { name: x, variable: u, limits: { peak: FILL_IN, rate: FILL_IN } }\n";
        let Err(Error::Config { line, message, .. }) = refuse_markers(Path::new("r.yaml"), text) else {
            panic!("accepted")
        };
        assert_eq!(line, Some(3));
        assert!(
            message
                .contains("these fields still say FILL_IN: sample_rate, drive 'x' limits.peak, drive 'x' limits.rate"),
            "{message}"
        );
        assert!(refuse_markers(Path::new("r.yaml"), "fmu: a.fmu\nsample_rate: 64\n").is_ok());
    }
}
