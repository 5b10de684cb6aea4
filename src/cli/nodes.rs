//! `sous nodes [KIND] [--markdown]`: the node reference, read off the registry: every kind
//! with its family, what it needs, its ports (direction, type, default, range or choices,
//! doc) and one use of it from the shipped trees. `docs/nodes.md` is `sous nodes --markdown`
//! (a test keeps it so).

use std::fmt::Write;
use std::path::{Path, PathBuf};

use sous_engine::{Capability, Category, NodeSpec, PortDecl, PortDirection, Registry};

use super::{did_you_mean, CliResult, Outcome};
use sous::registry::{registry, World};

#[derive(clap::Args)]
pub struct Args {
    /// One kind to describe (default: all, one line each).
    pub kind: Option<String>,
    /// Print the whole reference as Markdown (what docs/nodes.md holds).
    #[arg(long, conflicts_with = "kind")]
    pub markdown: bool,
    /// Where to look for an example of each kind.
    #[arg(long, default_value = "trees")]
    pub examples: PathBuf,
}

pub fn run(args: &Args) -> CliResult {
    let registry = registry()?;
    let trees = example_sources(&args.examples);
    if args.markdown {
        print!("{}", markdown(&registry, &trees));
        return Ok(Outcome::Ok);
    }
    match &args.kind {
        None => {
            for family in FAMILIES {
                println!("{}:", family.1);
                for spec in sorted(&registry)
                    .into_iter()
                    .filter(|s| s.category == family.0)
                {
                    println!("  {:<26} {}", spec.kind, first_sentence(spec.doc));
                }
            }
            println!("\n`sous nodes KIND` shows one kind's ports and an example.");
            Ok(Outcome::Ok)
        }
        Some(kind) => match registry.spec(kind) {
            Some(spec) => {
                print!("{}", describe(spec, &trees));
                Ok(Outcome::Ok)
            }
            None => {
                eprintln!(
                    "error: no node kind `{kind}`{}; `sous nodes` lists them",
                    did_you_mean(kind, registry.kinds())
                );
                Ok(Outcome::Failed)
            }
        },
    }
}

const FAMILIES: [(Category, &str); 4] = [
    (Category::Control, "control"),
    (Category::Decorator, "decorator"),
    (Category::Action, "action"),
    (Category::Condition, "condition"),
];

fn sorted(registry: &Registry<World>) -> Vec<&NodeSpec> {
    let mut specs: Vec<&NodeSpec> = registry.specs().collect();
    specs.sort_by_key(|s| s.kind);
    specs
}

fn first_sentence(doc: &str) -> &str {
    match doc.find(". ") {
        Some(end) => &doc[..=end],
        None => doc,
    }
}

fn family(c: Category) -> &'static str {
    FAMILIES.iter().find(|f| f.0 == c).map_or("node", |f| f.1)
}

fn needs(spec: &NodeSpec) -> String {
    if spec.needs.is_empty() {
        return "nothing of the world".into();
    }
    spec.needs
        .iter()
        .map(|c| match c {
            Capability::Robot => "the robot",
            Capability::Camera => "the camera",
        })
        .collect::<Vec<_>>()
        .join(" and ")
}

/// `float, ≥ 0, default 0.05` and the like.
fn port_terms(p: &PortDecl) -> String {
    let mut terms = vec![p.ty.to_string()];
    if let Some(b) = &p.bounds {
        terms.push(b.words());
    }
    if let Some(c) = &p.choices {
        let sep = if c.joined { " and/or " } else { " | " };
        terms.push(format!("one of {}", c.values.join(sep)));
    }
    match (&p.default, p.required) {
        (Some(v), _) => terms.push(format!("default {v}")),
        (None, true) => terms.push("required".into()),
        (None, false) => terms.push("optional".into()),
    }
    terms.join(", ")
}

fn direction(d: PortDirection) -> &'static str {
    match d {
        PortDirection::In => "in",
        PortDirection::Out => "out ($key)",
        PortDirection::InOut => "inout ($key)",
    }
}

fn describe(spec: &NodeSpec, trees: &[(String, String)]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} ({}; needs {})",
        spec.kind,
        family(spec.category),
        needs(spec)
    );
    let _ = writeln!(s, "  {}", spec.doc);
    if spec.ports.is_empty() {
        let _ = writeln!(s, "ports: none");
    } else {
        let _ = writeln!(s, "ports:");
        for p in &spec.ports {
            let _ = writeln!(
                s,
                "  {:<18} {:<13} {}",
                p.name,
                direction(p.direction),
                port_terms(p)
            );
            let _ = writeln!(s, "  {:<18} {}", "", p.doc);
        }
    }
    match example(spec.kind, trees) {
        Some((place, line)) => {
            let _ = writeln!(s, "example ({place}):");
            for l in line.lines() {
                let _ = writeln!(s, "  {l}");
            }
        }
        None => {
            let _ = writeln!(s, "example: none in the shipped trees");
        }
    }
    s
}

fn markdown(registry: &Registry<World>, trees: &[(String, String)]) -> String {
    let mut s = String::from(
        "# Node reference\n\nGenerated by `sous nodes --markdown` from the node registry (every \
         kind the `sous` binary knows, with its ports as the loader checks them); \
         `tests/node_reference.rs` keeps it current. Semantics of the built-in kinds: \
         [tree-format.md](tree-format.md#built-in-nodes).\n",
    );
    for (cat, title) in FAMILIES {
        let _ = writeln!(s, "\n## {}\n", capitalised(title));
        for spec in sorted(registry).into_iter().filter(|x| x.category == cat) {
            let _ = writeln!(
                s,
                "### `{}`\n\n{} Needs {}.\n",
                spec.kind,
                spec.doc,
                needs(spec)
            );
            if !spec.ports.is_empty() {
                s.push_str("| port | direction | type and range | what |\n|---|---|---|---|\n");
                for p in &spec.ports {
                    let _ = writeln!(
                        s,
                        "| `{}` | {} | {} | {} |",
                        p.name,
                        direction(p.direction),
                        port_terms(p).replace('|', "\\|"),
                        p.doc.replace('|', "\\|")
                    );
                }
                s.push('\n');
            }
            if let Some((place, line)) = example(spec.kind, trees) {
                let _ = writeln!(
                    s,
                    "In [{place}](../{}):\n\n```yaml\n{line}\n```\n",
                    place_file(&place)
                );
            }
        }
    }
    s
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
        .unwrap_or_default()
}

fn place_file(place: &str) -> &str {
    place.rsplit_once(':').map_or(place, |(f, _)| f)
}

/// The shipped tree files (and tree tests) under `dir`, sorted, with their text.
fn example_sources(dir: &Path) -> Vec<(String, String)> {
    let mut files = Vec::new();
    collect(dir, &mut files);
    files.sort();
    files
        .into_iter()
        .filter_map(|p| {
            let text = std::fs::read_to_string(&p).ok()?;
            Some((p.display().to_string(), text))
        })
        .collect()
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|x| x == "yaml") {
            out.push(p);
        }
    }
}

/// The first place in the shipped trees where `kind` is a node (`- kind:`, `kind: {`, or a
/// bare `- kind`), as `file:line` and the node's text: its line and up to
/// [`EXAMPLE_LINES`] more that are indented under it, left-aligned.
fn example(kind: &str, trees: &[(String, String)]) -> Option<(String, String)> {
    for (file, text) in trees {
        if file.contains("/scenes/") {
            continue;
        }
        let lines: Vec<&str> = text.lines().collect();
        for (n, line) in lines.iter().enumerate() {
            let t = line.trim_start().trim_start_matches("- ").trim_start();
            let is_node = t.strip_prefix(kind).is_some_and(|rest| {
                rest.is_empty() || rest.starts_with(": ") || rest == ":" || rest.starts_with(":\t")
            });
            if !is_node || t.starts_with('#') {
                continue;
            }
            let indent = line.len() - line.trim_start().len();
            let mut body = vec![&line[indent..]];
            for next in &lines[n + 1..] {
                let deeper = next.len() - next.trim_start().len() > indent;
                if !deeper || next.trim().is_empty() {
                    break;
                }
                if body.len() > EXAMPLE_LINES {
                    body.push("  …");
                    break;
                }
                body.push(next.get(indent..).unwrap_or(next.trim_start()));
            }
            return Some((format!("{file}:{}", n + 1), body.join("\n")));
        }
    }
    None
}

/// Lines of an example below its first.
const EXAMPLE_LINES: usize = 8;
