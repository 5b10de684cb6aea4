//! `dough_volume_fits`: whether the dough can make the target sheet at all. Rolling moves dough,
//! never makes it: the sheet's volume (the camera's area × the probe's thickness) fixes the
//! thickness it will have at the target diameter, so a target it cannot meet is known early.

use std::f64::consts::PI;

use sous_engine::{
    Action, Category, NodeSpec, PortDecl, PortError, Status, TickContext, ValueType,
};

/// Condition `dough_volume_fits`; stateless, and it writes nothing: a reactive parent ticks
/// it every tick.
pub struct DoughVolumeFits;

impl DoughVolumeFits {
    /// What `dough_volume_fits` is to the registry: name, category and ports (with units and
    /// defaults). It needs nothing of the world: its inputs are measurements.
    pub fn spec() -> NodeSpec {
        NodeSpec::new(
            "dough_volume_fits",
            Category::Condition,
            "Bounds the dough's volume by the camera's area × the probes' mean thickness and \
             succeeds when that volume spread over the target circle can give the target \
             thickness (± `tolerance`); otherwise fails with infeasible_target and what to \
             change. Succeeds without judging until `probed`.",
        )
        .port(PortDecl::input(
            "deviation",
            ValueType::Map,
            "the camera's last measurement (`dough_within_tolerance`): its `area`, m²",
        ))
        .port(PortDecl::input(
            "probed",
            ValueType::Bool,
            "whether `thickness` and `deviation` hold a probing yet (false: nothing to judge)",
        ))
        .port(PortDecl::input(
            "thickness",
            ValueType::Float,
            "the mean of probes across the sheet (`measure_thickness`), m",
        ))
        .port(PortDecl::input("target_diameter", ValueType::Float, "m").above(0.0))
        .port(PortDecl::input("target_thickness", ValueType::Float, "m").above(0.0))
        .port(
            PortDecl::input(
                "tolerance",
                ValueType::Float,
                "accepted |thickness − target|, m",
            )
            .at_least(0.0),
        )
        .port(
            PortDecl::input(
                "min_fill",
                ValueType::Float,
                "the least the volume can be, as a fraction of area × mean probe: a pin \
                 rests on the crest of its line and the outline takes in the thin rim, so \
                 area × mean is an upper bound (measured on the default ball: the volume \
                 is 0.75 of it at 60 % coverage, 0.96 at the end)",
            )
            .default(0.65)
            .above(0.0),
        )
    }
}

/// The thickness `volume` (m³) makes over a circle of `diameter` (m).
fn thickness_over(volume: f64, diameter: f64) -> f64 {
    volume / (PI * diameter * diameter / 4.0)
}

impl<W> Action<W> for DoughVolumeFits {
    fn on_start(&mut self, ctx: &mut TickContext<'_, W>) -> Status {
        let judged = (|| -> Result<Option<String>, String> {
            let probed: bool = ctx.input("probed").map_err(|e| e.to_string())?;
            if !probed {
                return Ok(None);
            }
            let thickness: f64 = ctx.input("thickness").map_err(|e| e.to_string())?;
            // The field alone: this runs every tick, and the map holds the whole outline.
            let area: f64 = ctx.input_field("deviation", "area").map_err(|e| match e {
                PortError::WrongType { .. } => {
                    "invalid_input: `deviation` has no number `area`".to_string()
                }
                e => e.to_string(),
            })?;
            let diameter: f64 = ctx.input("target_diameter").map_err(|e| e.to_string())?;
            let target: f64 = ctx.input("target_thickness").map_err(|e| e.to_string())?;
            let tolerance: f64 = ctx.input("tolerance").map_err(|e| e.to_string())?;
            let min_fill: f64 = ctx.input("min_fill").map_err(|e| e.to_string())?;
            if !(thickness > 0.0 && area > 0.0) {
                return Err(format!(
                    "invalid_input: thickness {thickness} m and area {area} m² must be positive"
                ));
            }
            // The volume lies in [min_fill, 1] × area × thickness, and so does the
            // thickness it makes at the target diameter.
            let volume = area * thickness;
            let most = thickness_over(volume, diameter);
            let least = min_fill * most;
            let (lo, hi) = (target - tolerance, target + tolerance);
            if least <= hi && most >= lo {
                return Ok(None);
            }
            let (too, reached) = if most < lo {
                ("thin", most)
            } else {
                ("thick", least)
            };
            // Over the circle where this volume is `target` thick.
            let fitting = diameter * (reached / target).sqrt();
            Ok(Some(format!(
                "infeasible_target: this dough (area {area:.4} m² seen × {:.2} mm probed) \
                 makes a {:.0} mm circle {:.2}–{:.2} mm thick, too {too} for {:.2} ± {:.2} mm; \
                 for {:.2} mm roll it to about {:.0} mm (target_diameter: {fitting:.3}), or \
                 set target_thickness near {:.2} mm, or use {:.0} % of this dough",
                thickness * 1e3,
                diameter * 1e3,
                least * 1e3,
                most * 1e3,
                target * 1e3,
                tolerance * 1e3,
                target * 1e3,
                fitting * 1e3,
                reached * 1e3,
                100.0 * target / reached,
            )))
        })();
        match judged {
            Ok(None) => Status::Success,
            Ok(Some(reason)) | Err(reason) => ctx.fail(reason),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_volume_spreads_thinner_over_a_wider_circle() {
        // 1.36e-4 m³ over 24 cm: 3.0 mm; over 28 cm: 2.2 mm (the infeasible target).
        assert!((thickness_over(1.36e-4, 0.24) - 3.006e-3).abs() < 1e-5);
        assert!((thickness_over(1.36e-4, 0.28) - 2.209e-3).abs() < 1e-5);
    }
}
