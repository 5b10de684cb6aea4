//! Finds where a field named by a path such as `items[1].position[0]` stands in a YAML text,
//! so that checks made after parsing (an item off its board) still point at a line and column.

use std::sync::Arc;

use sous_engine::yaml::spanned::{parse, YamlData};
use sous_engine::Span;

/// Line and column (1-based) of the value at `path` in `text`, or of the deepest part of the
/// path that exists; `None` when not even the first key is there.
pub fn locate(text: &str, path: &str) -> Option<(usize, usize)> {
    walk(text, path).map(|(place, _)| place)
}

/// Line and column of the value at `path` only when the whole path is in `text` (which file
/// of a scene and its bases wrote a field).
pub fn locate_exact(text: &str, path: &str) -> Option<(usize, usize)> {
    walk(text, path).and_then(|(place, whole)| whole.then_some(place))
}

/// The place of the deepest part of `path` found, and whether that was all of it.
fn walk(text: &str, path: &str) -> Option<((usize, usize), bool)> {
    let file: Arc<str> = Arc::from("");
    let doc = parse(text, &file).document?;
    let mut node = &doc;
    let mut found = None;
    for part in path.split('.') {
        let (key, indices) = split_indices(part);
        if !key.is_empty() {
            let YamlData::Map(entries) = &node.data else {
                return found.map(|f| (f, false));
            };
            let Some((k, v)) = entries.iter().find(|(k, _)| k.text == key) else {
                return found.map(|f| (f, false));
            };
            node = v;
            found = Some(place(match node.data {
                YamlData::Map(_) | YamlData::Seq(_) => &k.span,
                _ => &node.span,
            }));
        }
        for i in indices {
            match &node.data {
                YamlData::Seq(items) if i < items.len() => {
                    node = &items[i];
                    found = Some(place(&node.span));
                }
                _ => return found.map(|f| (f, false)),
            }
        }
    }
    found.map(|f| (f, true))
}

fn place(span: &Span) -> (usize, usize) {
    (span.line as usize, span.column as usize)
}

/// `position[0][1]` → (`position`, [0, 1]).
fn split_indices(part: &str) -> (&str, Vec<usize>) {
    let key_end = part.find('[').unwrap_or(part.len());
    let indices = part[key_end..]
        .split(['[', ']'])
        .filter(|s| !s.is_empty())
        .filter_map(|s| s.parse().ok())
        .collect();
    (&part[..key_end], indices)
}

#[cfg(test)]
mod tests {
    use super::{locate, locate_exact};

    const TEXT: &str = "board:\n  size: [0.3, 0.2, 0.02]\nitems:\n  - food: cucumber\n    position: [0.0, 0.5]\n  - { food: tofu, position: [0.1, 0.0] }\n";

    #[test]
    fn paths_point_at_their_values() {
        assert_eq!(locate(TEXT, "items[0].food"), Some((4, 11)));
        assert_eq!(locate(TEXT, "items[0].position[1]"), Some((5, 21)));
        assert_eq!(locate(TEXT, "items[1].food"), Some((6, 13)));
        // A missing field points at the deepest part that exists.
        assert_eq!(locate(TEXT, "items[1].size.length"), Some((6, 5)));
        assert_eq!(locate(TEXT, "nothing"), None);
        assert_eq!(locate_exact(TEXT, "items[1].food"), Some((6, 13)));
        assert_eq!(locate_exact(TEXT, "items[1].size.length"), None);
        assert_eq!(locate_exact(TEXT, "items[2]"), None);
    }
}
