//! The `fmuResourceLocation` URI handed to `fmi2Instantiate`, as a local path.

use std::path::PathBuf;

/// `file:///a/b%20c/resources`, `file:/a/b` or `file://localhost/a/b` → `/a/b...`.
/// Other schemes give `None`: the plant then runs without resources.
pub fn path_from_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let rest = match rest.strip_prefix("//") {
        Some(r) => r.strip_prefix("localhost").unwrap_or(r),
        None => rest,
    };
    if !rest.starts_with('/') {
        return None;
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let Ok(b) = u8::from_str_radix(std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?, 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

#[cfg(test)]
mod tests {
    use super::path_from_uri;
    use std::path::Path;

    #[test]
    fn file_uris_become_paths() {
        assert_eq!(path_from_uri("file:///tmp/a%20b/resources").as_deref(), Some(Path::new("/tmp/a b/resources")));
        assert_eq!(path_from_uri("file:/tmp/x").as_deref(), Some(Path::new("/tmp/x")));
        assert_eq!(path_from_uri("file://localhost/tmp/x").as_deref(), Some(Path::new("/tmp/x")));
        assert_eq!(path_from_uri("http://example.invalid/x"), None);
        assert_eq!(path_from_uri("file:relative"), None);
        assert_eq!(path_from_uri("file:///tmp/100%").as_deref(), Some(Path::new("/tmp/100%")));
    }
}
