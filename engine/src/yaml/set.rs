//! Blackboard entries set from outside the tree file (`sous run --set key=value`): a target
//! changed for one run without editing the mission. Only entries the tree declares can be
//! set, each to a value of the type it declares, so a typo cannot start a different mission.

use std::sync::Arc;

use crate::def::TreeDef;
use crate::value::{Value, ValueType};
use crate::yaml::loader::literal;
use crate::yaml::spanned::parse;

/// Sets the blackboard entry that `assignment` (`key=value`, the value in YAML: `0.26`,
/// `true`, `[0.5, 0.0, 0.3]`) names to its value. An int is taken where a float is declared;
/// any other change of type, an undeclared key or an unreadable value is an error that says
/// what the tree declares.
pub fn set_entry(tree: &mut TreeDef, assignment: &str) -> Result<(), String> {
    let Some((key, text)) = assignment.split_once('=') else {
        return Err(format!(
            "`--set {assignment}`: write key=value, e.g. --set target_diameter=0.26"
        ));
    };
    let key = key.trim();
    let Some(declared) = tree.blackboard.get(key) else {
        let known: Vec<&str> = tree.blackboard.keys().map(String::as_str).collect();
        return Err(format!(
            "`--set {key}`: the tree's blackboard declares no `{key}`{}",
            if known.is_empty() {
                " (it declares no entries)".to_string()
            } else {
                format!("; it declares {}", known.join(", "))
            }
        ));
    };
    let source: Arc<str> = Arc::from(format!("--set {key}"));
    let parsed = parse(text, &source);
    let value = match (parsed.diagnostics.first(), parsed.document) {
        (None, Some(doc)) => literal(&doc).map_err(|d| format!("`--set {key}`: {}", d.message))?,
        (Some(d), _) => return Err(format!("`--set {key}`: {}", d.message)),
        (None, None) => return Err(format!("`--set {key}=`: missing value")),
    };
    let value = match (declared.value_type(), value) {
        (ValueType::Float, Value::Int(i)) => Value::Float(i as f64),
        (want, v) if v.value_type() == want => v,
        (want, v) => {
            return Err(format!(
                "`--set {key}`: the tree declares `{key}` a {want}, and `{}` is a {}",
                text.trim(),
                v.value_type()
            ))
        }
    };
    if let Value::Float(f) = value {
        if !f.is_finite() {
            return Err(format!("`--set {key}`: {f} is not a finite number"));
        }
    }
    tree.blackboard.insert(key.to_string(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clock::Clock;
    use crate::registry::Registry;
    use crate::yaml::load_str;

    fn tree() -> TreeDef {
        let text = "blackboard:\n  target: 0.24\n  strokes: 3\ntree:\n  always_success: {}\n";
        let registry = Registry::<Clock>::new();
        match load_str(text, std::path::Path::new("t.yaml"), &registry) {
            Ok(loaded) => loaded.tree,
            Err(failure) => panic!("{failure}"),
        }
    }

    #[test]
    fn a_declared_entry_takes_a_value_of_its_type() {
        let mut t = tree();
        set_entry(&mut t, "target=0.26").unwrap();
        assert_eq!(t.blackboard["target"], Value::Float(0.26));
        set_entry(&mut t, "target = 1").unwrap();
        assert_eq!(t.blackboard["target"], Value::Float(1.0));
        set_entry(&mut t, "strokes=5").unwrap();
        assert_eq!(t.blackboard["strokes"], Value::Int(5));
    }

    #[test]
    fn an_unknown_key_a_wrong_type_or_no_value_is_refused_saying_why() {
        let mut t = tree();
        let e = set_entry(&mut t, "targte=0.26").unwrap_err();
        assert!(
            e.contains("declares no `targte`") && e.contains("strokes, target"),
            "{e}"
        );
        let e = set_entry(&mut t, "strokes=2.5").unwrap_err();
        assert!(
            e.contains("declares `strokes` a int") && e.contains("float"),
            "{e}"
        );
        assert!(set_entry(&mut t, "target")
            .unwrap_err()
            .contains("key=value"));
        assert!(set_entry(&mut t, "target=")
            .unwrap_err()
            .contains("missing value"));
        assert!(set_entry(&mut t, "target=.nan")
            .unwrap_err()
            .contains("finite"));
        assert!(set_entry(&mut t, "target=[1, 2").is_err());
        assert_eq!(t.blackboard["target"], Value::Float(0.24));
    }
}
