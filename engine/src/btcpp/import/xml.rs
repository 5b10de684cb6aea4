//! Reading the XML: files and their `<include>`s, trees, `<TreeNodesModel>` and sous's
//! `<SousBlackboard>`, with places mapped back to the file as written.

use super::nodes::parse_literal;
use super::*;

/// The text roxmltree parses and how its offsets map back to the file's. TinyXML2, BT.CPP's
/// parser, accepts a bare `&` in attributes (`code="a && b"`), which XML does not: each is read
/// as `&amp;`, and places are given in the file as written.
pub(super) struct Text {
    fixed: String,
    /// Offsets in `fixed` where `amp;` was inserted.
    inserted: Vec<usize>,
    /// Where each line of the original text starts.
    lines: Vec<usize>,
    original: String,
}

impl Text {
    pub(super) fn new(original: &str) -> Text {
        let mut fixed = String::with_capacity(original.len());
        let mut inserted = Vec::new();
        for (i, c) in original.char_indices() {
            fixed.push(c);
            if c == '&' && !is_entity(&original[i + 1..]) {
                inserted.push(fixed.len());
                fixed.push_str("amp;");
            }
        }
        let lines = std::iter::once(0)
            .chain(original.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Text {
            fixed,
            inserted,
            lines,
            original: original.to_string(),
        }
    }

    /// Line and column (1-based, in characters) in the original text of offset `pos` of
    /// the fixed one.
    pub(super) fn position(&self, pos: usize) -> (u32, u32) {
        let shift = 4 * self.inserted.partition_point(|&p| p < pos);
        let pos = pos.saturating_sub(shift).min(self.original.len());
        let line = self.lines.partition_point(|&start| start <= pos).max(1);
        let start = self.lines[line - 1];
        let column = self
            .original
            .get(start..pos)
            .map_or(1, |s| s.chars().count() + 1);
        (line as u32, column as u32)
    }

    /// The offset in the fixed text of a roxmltree line and column.
    pub(super) fn offset(&self, row: u32, col: u32) -> usize {
        let mut start = 0;
        for _ in 1..row {
            match self.fixed[start..].find('\n') {
                Some(i) => start += i + 1,
                None => break,
            }
        }
        self.fixed[start..]
            .char_indices()
            .nth(col.saturating_sub(1) as usize)
            .map_or(self.fixed.len(), |(i, _)| start + i)
    }
}

/// Whether `rest` (after a `&`) starts an entity or character reference.
pub(super) fn is_entity(rest: &str) -> bool {
    let Some(end) = rest.find(';') else {
        return false;
    };
    let name = &rest[..end];
    match name.strip_prefix('#') {
        Some(n) => match n.strip_prefix('x') {
            Some(hex) => !hex.is_empty() && hex.chars().all(|c| c.is_ascii_hexdigit()),
            None => !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()),
        },
        None => !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric()),
    }
}

pub(super) fn span_at(file: &Arc<str>, text: &Text, pos: usize) -> Span {
    let (line, column) = text.position(pos);
    Span {
        file: Arc::clone(file),
        line,
        column,
    }
}

pub(super) fn element(file: &Arc<str>, doc: &Text, node: roxmltree::Node<'_, '_>) -> Element {
    Element {
        tag: node.tag_name().name().to_string(),
        attrs: node
            .attributes()
            .map(|a| Attr {
                name: a.name().to_string(),
                value: a.value().to_string(),
                span: span_at(file, doc, a.range().start),
            })
            .collect(),
        children: node
            .children()
            .filter(|c| c.is_element())
            .map(|c| element(file, doc, c))
            .collect(),
        span: span_at(file, doc, node.range().start),
    }
}

impl Importer<'_> {
    /// Reads one file: its trees, models and includes. `from` is the `<include>` that named it.
    pub(super) fn read_file(&mut self, path: &Path, text: Option<&str>, from: Option<&Span>) {
        let file: Arc<str> = Arc::from(path.display().to_string());
        let nowhere = Span {
            file: Arc::clone(&file),
            line: 0,
            column: 0,
        };
        if self.reading.iter().any(|p| p == path) {
            let chain: Vec<String> = self
                .reading
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            self.error(
                from.unwrap_or(&nowhere),
                format!(
                    "include cycle: {} -> {}",
                    chain.join(" -> "),
                    path.display()
                ),
            );
            return;
        }
        if !self.read.insert(path.to_path_buf()) {
            return;
        }
        let owned;
        let text = match text {
            Some(t) => t,
            None => match self.reader.read(path) {
                Ok(bytes) => match String::from_utf8(bytes) {
                    Ok(s) => {
                        owned = s;
                        &owned
                    }
                    Err(_) => {
                        self.error(
                            from.unwrap_or(&nowhere),
                            format!("`{}` is not UTF-8", path.display()),
                        );
                        return;
                    }
                },
                Err(e) => {
                    self.error(
                        from.unwrap_or(&nowhere),
                        format!("cannot read `{}`: {e}", path.display()),
                    );
                    return;
                }
            },
        };
        let source = Text::new(text);
        if !source.inserted.is_empty() {
            let (line, column) = source.position(source.inserted[0]);
            let span = Span {
                file: Arc::clone(&file),
                line,
                column: column - 1,
            };
            self.warn(
                &span,
                "a bare `&` is read as `&amp;` (BT.CPP's parser accepts it, XML does not)",
            );
        }
        let doc = match roxmltree::Document::parse(&source.fixed) {
            Ok(doc) => doc,
            Err(e) => {
                let p = e.pos();
                let (line, column) = source.position(source.offset(p.row, p.col));
                let span = Span {
                    file: Arc::clone(&file),
                    line,
                    column,
                };
                let message = e.to_string();
                let message = message
                    .rsplit_once(" at ")
                    .map_or(message.as_str(), |(m, _)| m);
                self.error(&span, format!("malformed XML: {message}"));
                return;
            }
        };
        let doc_text = &source;
        let root = doc.root_element();
        let root_span = span_at(&file, doc_text, root.range().start);
        if root.tag_name().name() != "root" {
            self.error(
                &root_span,
                format!(
                    "a BehaviorTree.CPP file has a `<root>` element; found `<{}>`",
                    root.tag_name().name()
                ),
            );
            return;
        }
        let root = element(&file, doc_text, root);
        for attr in &root.attrs {
            match attr.name.as_str() {
                "BTCPP_format" => {
                    if attr.value != "4" {
                        self.warn(
                            &attr.span,
                            format!("BTCPP_format=\"{}\": read as version 4", attr.value),
                        );
                    }
                }
                "main_tree_to_execute" => {
                    if self.reading.is_empty() {
                        self.main = Some((attr.value.clone(), attr.span.clone()));
                    }
                }
                other => self.error(
                    &attr.span,
                    format!("unknown attribute `{other}` of `<root>`"),
                ),
            }
        }
        self.reading.push(path.to_path_buf());
        for child in &root.children {
            match child.tag.as_str() {
                "BehaviorTree" => self.behavior_tree(child),
                "TreeNodesModel" => self.models(child),
                "SousBlackboard" => self.initial_entries(child),
                "include" => match child.attr("path") {
                    Some(p) => {
                        if child.attr("ros_pkg").is_some() {
                            self.warn(&child.span, "`ros_pkg` is not supported: the path is read relative to this file");
                        }
                        let target = path.parent().unwrap_or(Path::new("")).join(&p.value);
                        self.read_file(&target, None, Some(&child.span));
                    }
                    None => self.error(&child.span, "`<include>` needs `path`"),
                },
                other => self.error(
                    &child.span,
                    format!("unknown element `<{other}>` under `<root>`"),
                ),
            }
        }
        self.reading.pop();
    }

    pub(super) fn behavior_tree(&mut self, e: &Element) {
        let id = match e.attr("ID") {
            Some(id) => id.clone(),
            // BT.CPP allows one tree without an ID.
            None => Attr {
                name: "ID".into(),
                value: "MainTree".into(),
                span: e.span.clone(),
            },
        };
        for attr in &e.attrs {
            if !matches!(attr.name.as_str(), "ID" | "_fullpath" | "_description") {
                self.warn(
                    &attr.span,
                    format!("attribute `{}` of `<BehaviorTree>` is not kept", attr.name),
                );
            }
        }
        if self.trees.iter().any(|t| t.id == id.value) {
            self.error(&id.span, format!("tree `{}` is declared twice", id.value));
            return;
        }
        let mut roots = e.children.iter().filter(|c| c.tag != "Metadata");
        let root = roots.next().cloned();
        if let Some(extra) = roots.next() {
            self.error(
                &extra.span,
                format!(
                    "`<BehaviorTree ID=\"{}\">` has more than one root node",
                    id.value
                ),
            );
        }
        if root.is_none() {
            self.error(
                &e.span,
                format!("`<BehaviorTree ID=\"{}\">` is empty", id.value),
            );
        }
        self.trees.push(XmlTree {
            id: id.value.clone(),
            root,
            span: e.span.clone(),
        });
    }

    pub(super) fn initial_entries(&mut self, e: &Element) {
        for entry in &e.children {
            let (Some(key), Some(value)) = (entry.attr("key"), entry.attr("value")) else {
                self.error(
                    &entry.span,
                    "a `<SousBlackboard>` entry needs `key` and `value`",
                );
                continue;
            };
            if !is_identifier(&key.value) {
                self.error(
                    &key.span,
                    format!("`{}` is not a sous entry name", key.value),
                );
                continue;
            }
            let ty = match entry.attr("type").map(|t| t.value.as_str()) {
                Some("bool") => ValueType::Bool,
                Some("int") => ValueType::Int,
                Some("float") => ValueType::Float,
                Some("string") => ValueType::String,
                Some("vector3") => ValueType::Vector3,
                Some("pose") => ValueType::Pose,
                Some("list") => ValueType::List,
                Some("map") => ValueType::Map,
                _ => ValueType::Any,
            };
            let parsed = parse_literal(&value.value, ty);
            self.blackboard
                .insert(key.value.clone(), parsed.coerce(ty).unwrap_or(parsed));
        }
    }

    pub(super) fn models(&mut self, e: &Element) {
        for node in &e.children {
            let Some(id) = node.attr("ID") else {
                self.warn(
                    &node.span,
                    format!("`<{}>` in `<TreeNodesModel>` has no `ID`", node.tag),
                );
                continue;
            };
            let mut model = Model {
                subtree: node.tag == "SubTree",
                ..Model::default()
            };
            let family = match node.tag.as_str() {
                "Action" => Some(Category::Action),
                "Condition" => Some(Category::Condition),
                "Control" => Some(Category::Control),
                "Decorator" => Some(Category::Decorator),
                _ => None,
            };
            if let Some(family) = family {
                self.families.insert(snake_case(&id.value), family);
            }
            for port in &node.children {
                let direction = match port.tag.as_str() {
                    "input_port" => PortDirection::In,
                    "output_port" => PortDirection::Out,
                    "inout_port" => PortDirection::InOut,
                    _ => continue,
                };
                if let Some(name) = port.attr("name") {
                    model.ports.insert(name.value.clone(), direction);
                    if let Some(default) = port.attr("default") {
                        model
                            .defaults
                            .insert(name.value.clone(), default.value.clone());
                    }
                }
            }
            self.models.insert(id.value.clone(), model);
        }
    }
}
