//! Seeded mutations of YAML text, for fuzzing loaders on the stable toolchain: the tree
//! loader and the tree-test reader (`engine/tests/mutations.rs`), the scene reader
//! (`sim/tests/scene_mutations.rs`). Each mutant is a small edit a person might make.

use rand::Rng;

/// Characters that change YAML structure when inserted.
pub const PUNCTUATION: &[u8] = b":-{}[],$\"'&*!|>#\n \t.";

/// `text` with one to three seeded mutations: a bit flipped, YAML punctuation inserted, a
/// byte removed, the text cut short, a line dropped or doubled, a line indented or dedented.
pub fn mutate(rng: &mut impl Rng, text: &str) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..rng.random_range(1..4) {
        if bytes.is_empty() {
            bytes.push(b'-');
        }
        let at = rng.random_range(0..bytes.len());
        match rng.random_range(0..6) {
            0 => bytes[at] ^= 1 << rng.random_range(0..7),
            1 => bytes.insert(at, PUNCTUATION[rng.random_range(0..PUNCTUATION.len())]),
            2 => {
                bytes.remove(at);
            }
            3 => bytes.truncate(at),
            4 => {
                // Drop or double the line around `at`.
                let start = bytes[..at]
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |i| i + 1);
                let end = bytes[at..]
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(bytes.len(), |i| at + i + 1);
                let line: Vec<u8> = bytes[start..end].to_vec();
                if rng.random_bool(0.5) {
                    bytes.drain(start..end);
                } else {
                    bytes.splice(start..start, line);
                }
            }
            _ => {
                // Indent or dedent a line by one space.
                let start = bytes[..at]
                    .iter()
                    .rposition(|&b| b == b'\n')
                    .map_or(0, |i| i + 1);
                if bytes.get(start) == Some(&b' ') {
                    bytes.remove(start);
                } else {
                    bytes.insert(start, b' ');
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}
