//! Ports held in a map: what a test of one action gives `TickContext::new` in place of a
//! tree's bindings.

use std::collections::BTreeMap;

use crate::context::{PortError, PortIo};
use crate::value::Value;

/// Port values by name; reading an unset port gives `None`, writing sets it.
#[derive(Clone, Debug, Default)]
pub struct MapPorts(pub BTreeMap<String, Value>);

impl PortIo for MapPorts {
    fn read(&self, port: &str) -> Result<Option<Value>, PortError> {
        Ok(self.0.get(port).cloned())
    }

    fn write(&mut self, port: &str, value: Value) -> Result<(), PortError> {
        self.0.insert(port.to_string(), value);
        Ok(())
    }
}
