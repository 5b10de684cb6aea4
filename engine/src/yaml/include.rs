//! Reading a tree file and the files it `include`s (paths relative to the including file),
//! catching include cycles, missing files and files that are not tree text.

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use crate::def::Span;
use crate::yaml::diagnostics::{Diagnostic, Sources};
use crate::yaml::spanned::{self, Yaml, YamlData};

/// Larger files are refused before they are read: no tree is that big.
pub const MAX_FILE_BYTES: u64 = 4 << 20;

/// Where the loader reads files from (the disk, or a map in tests and the fuzzer).
pub trait FileReader {
    /// The bytes of the file at `path`, or why it cannot be read (shown in a diagnostic).
    fn read(&self, path: &Path) -> Result<Vec<u8>, String>;

    /// Whether `path` names a file this reader can read (a tree's `scene:` is checked so).
    fn is_file(&self, path: &Path) -> bool {
        self.read(path).is_ok()
    }
}

/// Reads regular files from the disk, at most [`MAX_FILE_BYTES`] each.
pub struct DiskReader;

impl FileReader for DiskReader {
    fn read(&self, path: &Path) -> Result<Vec<u8>, String> {
        let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
        if !meta.is_file() {
            return Err("not a regular file".to_string());
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(format!(
                "{} bytes is more than the {} a tree file may have",
                meta.len(),
                MAX_FILE_BYTES
            ));
        }
        std::fs::read(path).map_err(|e| e.to_string())
    }
}

/// The files one load reads, with their diagnostics and texts.
pub struct Includes<'r> {
    reader: &'r dyn FileReader,
    diagnostics: Vec<Diagnostic>,
    sources: Sources,
}

impl<'r> Includes<'r> {
    /// Nothing read yet; files come from `reader`.
    pub fn new(reader: &'r dyn FileReader) -> Self {
        Includes {
            reader,
            diagnostics: Vec::new(),
            sources: Sources::default(),
        }
    }

    /// Whether `path` names a readable file.
    pub fn is_file(&self, path: &Path) -> bool {
        self.reader.is_file(path)
    }

    /// Reads the main file at `path` (or takes `text` for it) and parses it; `None` when it
    /// cannot be read, does not parse or is empty, with the reason among the diagnostics.
    pub fn read_main(&mut self, path: &Path, text: Option<&str>) -> Option<SourceDoc> {
        let file: Arc<str> = path.display().to_string().into();
        let at = Span {
            file: file.clone(),
            line: 1,
            column: 1,
        };
        let bytes = match text {
            Some(t) => t.as_bytes().to_vec(),
            None => match self.reader.read(path) {
                Ok(b) => b,
                Err(e) => {
                    self.diagnostics
                        .push(Diagnostic::error(&at, format!("cannot read `{file}`: {e}")));
                    return None;
                }
            },
        };
        self.parse(path, file, bytes, &at)
    }

    fn parse(
        &mut self,
        path: &Path,
        file: Arc<str>,
        bytes: Vec<u8>,
        at: &Span,
    ) -> Option<SourceDoc> {
        let parsed = match spanned::parse_bytes(&bytes, &file) {
            Ok(p) => {
                self.sources
                    .insert(file.clone(), String::from_utf8_lossy(&bytes).into());
                p
            }
            Err(d) => {
                self.diagnostics.push(d);
                return None;
            }
        };
        let broken = parsed.diagnostics.iter().any(Diagnostic::is_error);
        self.diagnostics.extend(parsed.diagnostics);
        if broken {
            return None;
        }
        match parsed.document {
            Some(Yaml {
                data: YamlData::Null,
                ..
            })
            | None => {
                self.diagnostics.push(
                    Diagnostic::error(at, "the file is empty")
                        .with_hint("a tree file needs at least `tree:` with a root node"),
                );
                None
            }
            Some(doc) => Some(SourceDoc {
                doc,
                path: path.to_path_buf(),
            }),
        }
    }

    /// Every file `main` includes, directly or not, depth first in file order; each read once.
    pub fn resolve(&mut self, main: &SourceDoc) -> Vec<SourceDoc> {
        let mut out = Vec::new();
        let mut chain = vec![(normal(&main.path), main.path.display().to_string())];
        let mut done = vec![normal(&main.path)];
        self.visit(main, &mut chain, &mut done, &mut out);
        out
    }

    fn visit(
        &mut self,
        doc: &SourceDoc,
        chain: &mut Vec<(PathBuf, String)>,
        done: &mut Vec<PathBuf>,
        out: &mut Vec<SourceDoc>,
    ) {
        for (target, span) in self.include_list(doc) {
            let path = doc.path.parent().unwrap_or(Path::new("")).join(&target);
            let key = normal(&path);
            if let Some(pos) = chain.iter().position(|(p, _)| *p == key) {
                let cycle: Vec<&str> = chain[pos..]
                    .iter()
                    .map(|(_, shown)| shown.as_str())
                    .chain(std::iter::once(chain[pos].1.as_str()))
                    .collect();
                self.diagnostics.push(
                    Diagnostic::error(&span, format!("include cycle: {}", cycle.join(" → ")))
                        .with_hint("files may include each other only without a loop"),
                );
                continue;
            }
            if done.contains(&key) {
                continue;
            }
            done.push(key.clone());
            let shown = path.display().to_string();
            let file: Arc<str> = shown.as_str().into();
            let bytes = match self.reader.read(&path) {
                Ok(b) => b,
                Err(e) => {
                    self.diagnostics.push(
                        Diagnostic::error(&span, format!("cannot include `{target}`: {e}"))
                            .with_hint(format!(
                                "include paths are relative to the including file; this one is `{file}`"
                            )),
                    );
                    continue;
                }
            };
            if let Some(included) = self.parse(&path, file, bytes, &span) {
                chain.push((key, shown));
                self.visit(&included, chain, done, out);
                chain.pop();
                out.push(included);
            }
        }
    }

    /// `include: file.yaml` or `include: [a.yaml, b.yaml]`.
    fn include_list(&mut self, doc: &SourceDoc) -> Vec<(String, Span)> {
        let Some(v) = doc.doc.get("include") else {
            return Vec::new();
        };
        let items: Vec<&Yaml> = match &v.data {
            YamlData::Seq(items) => items.iter().collect(),
            _ => vec![v],
        };
        let mut out = Vec::new();
        for item in items {
            match item.as_str() {
                Some(s) if !s.is_empty() => out.push((s.to_string(), item.span.clone())),
                _ => self.diagnostics.push(
                    Diagnostic::error(
                        &item.span,
                        format!(
                            "`include` takes a file path or a list of them; found {}",
                            item.describe()
                        ),
                    )
                    .with_hint("write `include: subtrees/rolling.yaml`"),
                ),
            }
        }
        out
    }

    /// The diagnostics found and the text of every file read.
    pub fn finish(self) -> (Vec<Diagnostic>, Sources) {
        (self.diagnostics, self.sources)
    }
}

/// A path with `.` and `a/..` removed, so one file reached two ways is recognised.
fn normal(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// A document read from a file, with the file's display name and directory.
pub struct SourceDoc {
    /// The parsed document.
    pub doc: Yaml,
    /// The path the file was read from.
    pub path: PathBuf,
}

impl SourceDoc {
    /// The file's display name, as in its spans.
    pub fn file(&self) -> Arc<str> {
        self.doc.span.file.clone()
    }
}
