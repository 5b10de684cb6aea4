//! The parsed, not yet built form of a tree file: what the YAML loader produces and the tree
//! builder consumes. Every element keeps the place it came from, for diagnostics.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use crate::ports::PortDirection;
use crate::value::Value;

/// A place in a source file: 1-based line and column.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file's path as given to the loader, displayed; shared by every span in that file.
    pub file: Arc<str>,
    /// 1-based line.
    pub line: u32,
    /// 1-based column, counted in characters.
    pub column: u32,
}

/// A parameter as written: a literal or a blackboard reference `$key` / `$key.field`.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    /// A value written in the file.
    Literal(Value),
    /// A blackboard reference: `$stroke.start` gives key `stroke`, fields `["start"]`.
    Ref {
        /// The blackboard entry.
        key: String,
        /// The dotted field path after the key, outermost first; empty for a plain `$key`.
        fields: Vec<String>,
    },
}

/// A node parameter as written, with where its value is.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The literal or reference.
    pub value: ParamValue,
    /// Where the value is written.
    pub span: Span,
}

/// One node as written in the tree file.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeDef {
    /// The YAML kind (`sequence`, `roll`, `subtree`).
    pub kind: String,
    /// The `name` parameter, when given.
    pub name: Option<String>,
    /// Path of the node from its tree's root (`tree/sequence[1]/fallback/roll`), used to
    /// address unnamed nodes.
    pub path: String,
    /// Parameters other than `name`, `child` and `children`.
    pub params: BTreeMap<String, Param>,
    /// Child nodes in file order (from `child` or `children`); empty for leaves.
    pub children: Vec<NodeDef>,
    /// Where the node's kind key is written.
    pub span: Span,
    /// Pre- and post-conditions (`_skip_if`, `_on_success`, …), in the order of
    /// [`ConditionKind::ALL`]; empty for most nodes.
    pub conditions: Vec<Condition>,
}

impl NodeDef {
    /// The name that addresses this node in traces and tests: its `name`, else its path.
    pub fn id(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.path)
    }
}

/// A pre- or post-condition attribute of a node, as BT.CPP v4's `_skipIf` family: an
/// expression checked before the node runs, or a script run after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Which attribute this is.
    pub kind: ConditionKind,
    /// The expression (pre-conditions) or script (post-conditions), evalexpr syntax.
    pub code: String,
    /// Where the attribute is written.
    pub span: Span,
}

/// Which condition attribute, in the order BT.CPP checks them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ConditionKind {
    /// `_failure_if`: the node fails without being ticked when the expression is true.
    FailureIf,
    /// `_success_if`: the node succeeds without being ticked when the expression is true.
    SuccessIf,
    /// `_skip_if`: the node is `Skipped` without being ticked when the expression is true.
    SkipIf,
    /// `_while`: checked before every tick, also while the node runs; when false the node is
    /// `Skipped` (halted first if it was running).
    While,
    /// `_on_success`: script run when the node succeeds.
    OnSuccess,
    /// `_on_failure`: script run when the node fails.
    OnFailure,
    /// `_on_halted`: script run when the node is halted while running.
    OnHalted,
    /// `_post`: script run when the node succeeds or fails (after `_on_success`/`_on_failure`).
    Post,
}

impl ConditionKind {
    /// Every kind, pre-conditions first, in the order BT.CPP checks them.
    pub const ALL: [ConditionKind; 8] = [
        ConditionKind::FailureIf,
        ConditionKind::SuccessIf,
        ConditionKind::SkipIf,
        ConditionKind::While,
        ConditionKind::OnSuccess,
        ConditionKind::OnFailure,
        ConditionKind::OnHalted,
        ConditionKind::Post,
    ];

    /// The key in a node's YAML map.
    pub fn key(self) -> &'static str {
        match self {
            ConditionKind::FailureIf => "_failure_if",
            ConditionKind::SuccessIf => "_success_if",
            ConditionKind::SkipIf => "_skip_if",
            ConditionKind::While => "_while",
            ConditionKind::OnSuccess => "_on_success",
            ConditionKind::OnFailure => "_on_failure",
            ConditionKind::OnHalted => "_on_halted",
            ConditionKind::Post => "_post",
        }
    }

    /// The attribute in BehaviorTree.CPP's XML.
    pub fn btcpp(self) -> &'static str {
        match self {
            ConditionKind::FailureIf => "_failureIf",
            ConditionKind::SuccessIf => "_successIf",
            ConditionKind::SkipIf => "_skipIf",
            ConditionKind::While => "_while",
            ConditionKind::OnSuccess => "_onSuccess",
            ConditionKind::OnFailure => "_onFailure",
            ConditionKind::OnHalted => "_onHalted",
            ConditionKind::Post => "_post",
        }
    }

    /// The kind whose YAML key is `key` (`_skip_if`); `None` for any other key.
    pub fn from_key(key: &str) -> Option<ConditionKind> {
        ConditionKind::ALL.into_iter().find(|k| k.key() == key)
    }

    /// The kind whose BT.CPP XML attribute is `attribute` (`_skipIf`); `None` for any other.
    pub fn from_btcpp(attribute: &str) -> Option<ConditionKind> {
        ConditionKind::ALL
            .into_iter()
            .find(|k| k.btcpp() == attribute)
    }

    /// A pre-condition is an expression checked before the node runs; the others are
    /// scripts run after it.
    pub fn is_pre(self) -> bool {
        self <= ConditionKind::While
    }
}

/// A subtree declared under `subtrees:` with its ports.
#[derive(Clone, Debug, PartialEq)]
pub struct SubtreeDef {
    /// The name under `subtrees:`, by which `subtree` nodes refer to it.
    pub name: String,
    /// The declared ports, by name.
    pub ports: BTreeMap<String, PortDirection>,
    /// The subtree's root node.
    pub root: NodeDef,
    /// Where the subtree is declared.
    pub span: Span,
}

/// A whole tree file after `include`s are merged.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeDef {
    /// The file's `name:`, when given.
    pub name: Option<String>,
    /// Scene file of a mission, resolved relative to the tree file.
    pub scene: Option<PathBuf>,
    /// Initial blackboard entries.
    pub blackboard: BTreeMap<String, Value>,
    /// The root node of the main tree.
    pub root: NodeDef,
    /// Subtrees by name, included files' merged in.
    pub subtrees: BTreeMap<String, SubtreeDef>,
    /// The file this tree was read from.
    pub source: PathBuf,
    /// What a run of this tree is judged by (`report:`), when the file says.
    pub report: Option<ReportDef>,
}

/// A node whose successes are events of the run (a stroke done, a slice cut).
#[derive(Clone, Debug, PartialEq)]
pub struct ReportEvent {
    /// The node's `name`.
    pub node: String,
    /// What one event is called (`stroke`): counted as `<label>s`, marked `<label> N`.
    pub label: String,
    /// Where the event is declared.
    pub span: Span,
}

/// A value the progress line shows while the mission runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressItem {
    /// The text shown before the value.
    pub label: String,
    /// The blackboard reference shown (`$deviation.shape_error`).
    pub key: String,
    /// The dotted field path after the key (`["shape_error"]`); empty for a plain `$key`.
    pub fields: Vec<String>,
    /// How to show it: `percent`, `mm`, `n` (newtons), `s`, or `number`.
    pub unit: String,
    /// Where the item is declared.
    pub span: Span,
}

/// One metric the report computes and checks: a measure the world provides, with its
/// parameters and criterion (`max`, `min`, `abs_max`, `target` + `tolerance` or
/// `relative_tolerance`) as literals or blackboard references.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricDef {
    /// Name of the measure, as the world provides it.
    pub measure: String,
    /// The measure's parameters and its criterion (`max`, `target`, …), by key.
    pub params: BTreeMap<String, Param>,
    /// Where the metric is declared.
    pub span: Span,
}

/// The whole `report:` section.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportDef {
    /// Nodes whose successes are counted as events (`events:`).
    pub events: Vec<ReportEvent>,
    /// Values shown on the progress line (`progress:`).
    pub progress: Vec<ProgressItem>,
    /// Metrics computed and checked at the end of the run (`metrics:`).
    pub metrics: Vec<MetricDef>,
}
