//! Which file of the run directory a request names, if any: the viewer serves the run's own
//! files and nothing else, however the path is spelt (`..`, `%2e%2e`, `%2f`, a backslash, a
//! symbolic link that leads out).

use std::path::{Component, Path, PathBuf};

/// Why a request path names no file to serve.
#[derive(Debug, PartialEq, Eq)]
pub enum Refusal {
    /// The path would leave the run directory, or is not a plain relative path (403).
    Outside,
    /// Inside the run directory, but no such file (404).
    Missing,
}

/// The file under `root` (a canonical directory) that the URL path `raw` (after the route's
/// prefix, still percent-encoded, without the query) names.
pub fn resolve(root: &Path, raw: &str) -> Result<PathBuf, Refusal> {
    let decoded = percent_decode(raw).ok_or(Refusal::Outside)?;
    if decoded.is_empty() || decoded.contains(['\\', '\0']) {
        return Err(Refusal::Outside);
    }
    let rel = Path::new(&decoded);
    let plain = rel.components().all(|c| matches!(c, Component::Normal(_)));
    if !plain
        || decoded
            .split('/')
            .any(|s| s.is_empty() || s == "." || s == "..")
    {
        return Err(Refusal::Outside);
    }
    let path = root.join(rel);
    // A link inside the directory may point anywhere: judge where it leads.
    let real = path.canonicalize().map_err(|_| Refusal::Missing)?;
    if !real.starts_with(root) {
        return Err(Refusal::Outside);
    }
    if !real.is_file() {
        return Err(Refusal::Missing);
    }
    Ok(real)
}

/// `%XX` decoding of a URL path; `None` for a malformed escape or bytes that are not UTF-8.
/// `+` stays itself (it means a space only in query strings).
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            let hex = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The `Content-Type` of a served file, from its extension.
pub fn content_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()) {
        Some("json") => "application/json",
        Some("jsonl") => "application/x-ndjson",
        Some("csv") => "text/csv; charset=utf-8",
        Some("md") => "text/markdown; charset=utf-8",
        Some("png") => "image/png",
        Some("yaml") => "text/yaml; charset=utf-8",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_dir() -> (PathBuf, PathBuf) {
        let base = std::env::temp_dir().join(format!("sous-view-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let run = base.join("run");
        std::fs::create_dir_all(run.join("frames")).expect("dirs");
        std::fs::write(run.join("trace.jsonl"), "{}\n").expect("write");
        std::fs::write(run.join("frames/000001_x_raw.png"), "png").expect("write");
        std::fs::write(base.join("secret.txt"), "no").expect("write");
        (base, run.canonicalize().expect("canonical"))
    }

    #[test]
    fn only_files_of_the_run_directory_are_served() {
        let (base, root) = run_dir();
        assert_eq!(resolve(&root, "trace.jsonl"), Ok(root.join("trace.jsonl")));
        assert_eq!(
            resolve(&root, "frames/000001_x_raw.png"),
            Ok(root.join("frames/000001_x_raw.png"))
        );
        assert_eq!(
            resolve(&root, "frames%2F000001_x_raw.png"),
            Ok(root.join("frames/000001_x_raw.png"))
        );
        for outside in [
            "../secret.txt",
            "%2e%2e/secret.txt",
            "%2E%2E%2Fsecret.txt",
            "frames/../../secret.txt",
            "..%5csecret.txt",
            "/etc/passwd",
            "%2fetc%2fpasswd",
            "./trace.jsonl",
            "frames//000001_x_raw.png",
            "trace.jsonl%00",
            "%zz",
            "%c3%28",
            "",
        ] {
            assert_eq!(resolve(&root, outside), Err(Refusal::Outside), "{outside}");
        }
        assert_eq!(resolve(&root, "nothing.json"), Err(Refusal::Missing));
        assert_eq!(resolve(&root, "frames"), Err(Refusal::Missing));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(base.join("secret.txt"), root.join("link.txt"))
                .expect("symlink");
            assert_eq!(resolve(&root, "link.txt"), Err(Refusal::Outside));
        }
        std::fs::remove_dir_all(&base).ok();
    }
}
