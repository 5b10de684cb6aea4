//! `cut_event`: a condition on the event `monitor_cut` writes: succeeds iff the current event
//! is the one asked for (or one of several, `on_board|through`), so a tree can say "slice
//! until the monitor says through" or "fail the slice when it slips".

use sous_engine::{Action, Category, NodeSpec, PortDecl, Status, TickContext, ValueType};

use super::invalid;
use crate::events::CutEvent;

/// What `cut_event` is to the registry: name, category, ports (with units and defaults).
pub fn spec() -> NodeSpec {
    NodeSpec::new("cut_event", Category::Condition, "Succeeds iff `event` (written by `monitor_cut`) is `is`, or one of its `|`-separated events; fails otherwise, and fails with `invalid_input` on a name that is no cut event.")
        .port(PortDecl::input("is", ValueType::String, "the event to wait for: in_air | on_item | slicing | slipping | on_board | through, or several joined by `|`").some_of(&CutEvent::NAMES))
        .port(PortDecl::input("event", ValueType::String, "the current event, as `monitor_cut` writes it (e.g. `$event`)"))
}

/// Parses `is`: one event name or several joined by `|`.
pub fn parse_events(text: &str) -> Result<Vec<CutEvent>, String> {
    text.split('|')
        .map(|name| name.trim().parse::<CutEvent>())
        .collect()
}

/// Condition `cut_event`: succeeds iff the `event` written by `monitor_cut` is one of the
/// events named in `is` (see [`parse_events`]).
#[derive(Default)]
pub struct CutEventCondition;

impl<W> Action<W> for CutEventCondition {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let read = || -> Result<(Vec<CutEvent>, CutEvent), String> {
            let wanted = parse_events(&ctx.input::<String>("is").map_err(invalid)?)
                .map_err(|e| format!("invalid_input: is: {e}"))?;
            let current = ctx
                .input::<String>("event")
                .map_err(invalid)?
                .parse::<CutEvent>()
                .map_err(|e| format!("invalid_input: event: {e}"))?;
            Ok((wanted, current))
        };
        match read() {
            Ok((wanted, current)) if wanted.contains(&current) => Status::Success,
            Ok((wanted, current)) => ctx.fail(format!(
                "not_yet: the knife is {current}, not {}",
                wanted
                    .iter()
                    .map(|e| e.as_str())
                    .collect::<Vec<_>>()
                    .join(" or ")
            )),
            Err(reason) => ctx.fail(reason),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alternatives_parse_and_unknown_names_are_refused() {
        assert_eq!(
            parse_events("on_board | through"),
            Ok(vec![CutEvent::OnBoard, CutEvent::Through])
        );
        assert_eq!(parse_events("slicing"), Ok(vec![CutEvent::Slicing]));
        assert!(parse_events("through|done").unwrap_err().contains("done"));
        assert!(parse_events("").is_err());
    }
}
