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
    pub file: Arc<str>,
    pub line: u32,
    pub column: u32,
}

/// A parameter as written: a literal or a blackboard reference `$key` / `$key.field`.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Literal(Value),
    /// `key` is the blackboard entry; `fields` the dotted path after it (`$stroke.start`
    /// gives key `stroke`, fields `["start"]`).
    Ref {
        key: String,
        fields: Vec<String>,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub value: ParamValue,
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
    pub children: Vec<NodeDef>,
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
    pub kind: ConditionKind,
    /// The expression (pre-conditions) or script (post-conditions), evalexpr syntax.
    pub code: String,
    pub span: Span,
}

/// Which condition attribute, in the order BT.CPP checks them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ConditionKind {
    FailureIf,
    SuccessIf,
    SkipIf,
    While,
    OnSuccess,
    OnFailure,
    OnHalted,
    Post,
}

impl ConditionKind {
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

    pub fn from_key(key: &str) -> Option<ConditionKind> {
        ConditionKind::ALL.into_iter().find(|k| k.key() == key)
    }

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
    pub name: String,
    pub ports: BTreeMap<String, PortDirection>,
    pub root: NodeDef,
    pub span: Span,
}

/// A whole tree file after `include`s are merged.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeDef {
    pub name: Option<String>,
    /// Scene file of a mission, resolved relative to the tree file.
    pub scene: Option<PathBuf>,
    /// Initial blackboard entries.
    pub blackboard: BTreeMap<String, Value>,
    pub root: NodeDef,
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
    pub span: Span,
}

/// A value the progress line shows while the mission runs.
#[derive(Clone, Debug, PartialEq)]
pub struct ProgressItem {
    pub label: String,
    /// The blackboard reference shown (`$deviation.shape_error`).
    pub key: String,
    pub fields: Vec<String>,
    /// How to show it: `percent`, `mm`, `n` (newtons), `s`, or `number`.
    pub unit: String,
    pub span: Span,
}

/// One metric the report computes and checks: a measure the world provides, with its
/// parameters and criterion (`max`, `min`, `abs_max`, `target` + `tolerance` or
/// `relative_tolerance`) as literals or blackboard references.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricDef {
    pub measure: String,
    pub params: BTreeMap<String, Param>,
    pub span: Span,
}

/// The whole `report:` section.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportDef {
    pub events: Vec<ReportEvent>,
    pub progress: Vec<ProgressItem>,
    pub metrics: Vec<MetricDef>,
}
