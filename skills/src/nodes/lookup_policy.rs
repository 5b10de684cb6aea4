//! `lookup_policy`: the force policy learned for an item's firmness (seed 002 §III-D): the
//! firmness level from the given level or from seed 000's reference hardness w, the policy
//! from the table of learned policies (`trees/materials/firmness.yaml` by default).

use sous_engine::{Action, Category, NodeSpec, PortDecl, Status, TickContext, Value, ValueType};

use super::{invalid, or_fail};
use crate::firmness::{level_of, PolicyTable};

/// The shipped table (`trees/materials/firmness.yaml`).
pub const SHIPPED: &str = include_str!("../../../trees/materials/firmness.yaml");

/// What `lookup_policy` is to the registry: name, category, ports (with units and defaults).
pub fn spec() -> NodeSpec {
    NodeSpec::new("lookup_policy", Category::Action, "Writes the force policy θ learned for the item's firmness level (given, or from its reference hardness w), from the table of learned policies.")
        .port(PortDecl::input("firmness", ValueType::Int, "firmness level, 1 (softest) to 10").optional())
        .port(PortDecl::input("hardness", ValueType::Float, "seed 000's reference hardness w, N (force of a 1 cm disc pressed 5 mm): gives the level when `firmness` is not set").optional())
        .port(PortDecl::input("table", ValueType::String, "YAML table of learned policies (default: the shipped trees/materials/firmness.yaml)").optional())
        .port(PortDecl::output("theta", ValueType::List, "the policy's four parameters, for `force_cut`"))
        .port(PortDecl::output("level", ValueType::Int, "the table's level the policy comes from (the nearest one learned)").optional())
}

/// Action `lookup_policy`: writes the θ learned for the item's firmness level (seed 002
/// §III-D; given, or from the reference hardness w), read from a
/// [`crate::firmness::PolicyTable`].
#[derive(Default)]
pub struct LookupPolicy;

impl<W> Action<W> for LookupPolicy {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        or_fail(ctx, |ctx| {
            let level = match (
                ctx.input_opt::<i64>("firmness").map_err(invalid)?,
                ctx.input_opt::<f64>("hardness").map_err(invalid)?,
            ) {
                (Some(l), _) if (1..=10).contains(&l) => l as u8,
                (Some(l), _) => {
                    return Err(format!(
                        "invalid_input: firmness {l}: levels run from 1 to 10"
                    ))
                }
                (None, Some(w)) if w.is_finite() && w > 0.0 => level_of(w),
                (None, Some(w)) => {
                    return Err(format!(
                        "invalid_input: hardness {w} N: expected a positive force"
                    ))
                }
                (None, None) => {
                    return Err("invalid_input: set `firmness` or `hardness`".into());
                }
            };
            let table = match ctx.input_opt::<String>("table").map_err(invalid)? {
                Some(path) => {
                    let text = std::fs::read_to_string(&path)
                        .map_err(|e| format!("invalid_input: table `{path}`: {e}"))?;
                    PolicyTable::from_yaml(&text, &path)
                }
                None => PolicyTable::from_yaml(SHIPPED, "trees/materials/firmness.yaml"),
            }
            .map_err(|e| format!("invalid_input: {e}"))?;
            let (from, entry) = table
                .nearest(level)
                .ok_or("invalid_input: the policy table has no level")?;
            let theta = Value::List(entry.theta.iter().map(|x| Value::Float(*x)).collect());
            ctx.set_output("theta", theta).map_err(invalid)?;
            ctx.set_output("level", from as i64).map_err(invalid)?;
            Ok(Status::Success)
        })
    }

    fn on_running(&mut self, _ctx: &mut TickContext<'_, W>) -> Status {
        Status::Success
    }
}
