//! Decorators: one child, whose status they transform, repeat or guard.

pub(crate) mod delay;
pub(crate) mod force_failure;
pub(crate) mod force_success;
pub(crate) mod inverter;
pub(crate) mod keep_running_until_failure;
pub(crate) mod r#loop;
pub(crate) mod precondition;
pub(crate) mod repeat;
pub(crate) mod repeat_until_success;
pub(crate) mod retry;
pub(crate) mod run_once;
pub(crate) mod timeout;

use crate::def::NodeDef;
use crate::nodes::expect_children;

pub(crate) fn expect_child(def: &NodeDef) -> Result<(), String> {
    expect_children(def, 1, 1)
}

/// Reads an `int` parameter that is either −1 ("forever") or at least `min`.
pub(crate) fn count_param<W>(
    cx: &crate::node_cx::NodeCx<'_, '_, W>,
    port: &str,
    min: i64,
) -> Result<i64, String> {
    let value = cx
        .input::<i64>(port)
        .map_err(|e| e.to_string())?
        .unwrap_or(-1);
    if value == -1 || value >= min {
        Ok(value)
    } else {
        Err(format!(
            "`{port}` must be -1 (forever) or at least {min}, found {value}"
        ))
    }
}

/// Reads a `seconds` parameter: finite and not negative.
pub(crate) fn seconds_param<W>(cx: &crate::node_cx::NodeCx<'_, '_, W>) -> Result<f64, String> {
    let seconds = cx
        .input::<f64>("seconds")
        .map_err(|e| e.to_string())?
        .unwrap_or(0.0);
    if seconds.is_finite() && seconds >= 0.0 {
        Ok(seconds)
    } else {
        Err(format!(
            "`seconds` must be finite and not negative, found {seconds}"
        ))
    }
}
