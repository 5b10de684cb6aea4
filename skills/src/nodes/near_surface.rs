//! `near_surface`: a condition on where the tool is: its TCP within a distance above a
//! horizontal surface whose pose vision gave (the cutting board's marker), e.g. a knife whose
//! edge has reached the board at the bottom of a cut.

use sous_engine::{
    Action, Capability, Category, NodeSpec, PortDecl, Pose, Status, TickContext, ValueType,
};

use super::{invalid, measured};
use crate::robot::Robot;

/// What `near_surface` is to the registry: name, category, ports (with units and defaults)
/// and the robot it needs.
pub fn spec() -> NodeSpec {
    NodeSpec::new("near_surface", Category::Condition, "Succeeds iff the TCP is less than `within` above the surface whose pose is `surface` (its height is the pose's z, e.g. the board marker's); fails otherwise.")
        .port(PortDecl::input("surface", ValueType::Pose, "a pose on the surface (only its height is used), m"))
        .port(PortDecl::input("within", ValueType::Float, "distance above the surface that counts as on it, m").default(0.003))
        .needs(Capability::Robot)
}

/// Condition `near_surface`: succeeds iff the TCP is less than `within` (m) above the height
/// of the pose `surface`.
#[derive(Default)]
pub struct NearSurface;

impl<W: Robot> Action<W> for NearSurface {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let read = |ctx: &mut TickContext<'_, W>| -> Result<(f64, f64, f64), String> {
            let surface: Pose = ctx.input("surface").map_err(invalid)?;
            let within: f64 = ctx.input("within").map_err(invalid)?;
            let z = measured(ctx)?.tcp.translation.z;
            Ok((surface.position[2], within, z))
        };
        match read(ctx) {
            Ok((surface, within, z)) if z - surface < within => Status::Success,
            Ok((surface, _, z)) => ctx.fail(format!(
                "not_near: the TCP is {:.1} mm above the surface",
                (z - surface) * 1e3
            )),
            Err(reason) => ctx.fail(reason),
        }
    }
}
