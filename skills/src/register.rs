//! Registers every skill node with an engine registry, for any world that is a `Robot`.

use sous_engine::{Action, Registry, RegistryError};

use crate::nodes::{
    approach, cut, cut_event, force_cut, lookup_policy, measure_thickness, monitor_cut,
    near_surface, plan_slices, probe_material, reach_until_contact, recover, retract, roll, slice,
    to_world, SkillContext,
};
use crate::robot::Robot;

/// Registers the skill nodes (approach, retract, roll, cut, slice, reach_until_contact,
/// probe_material, measure_thickness, recover, the cut event monitor: monitor_cut,
/// cut_event, and seed 002's learned force cut: lookup_policy, force_cut) with the shipped
/// demonstrations as their models.
pub fn register<W: Robot + 'static>(registry: &mut Registry<W>) -> Result<(), RegistryError> {
    register_with(registry, SkillContext::shipped())
}

/// Like [`register`], with the skills read from another library (another demos directory,
/// or other fit options).
pub fn register_with<W: Robot + 'static>(
    registry: &mut Registry<W>,
    skills: SkillContext,
) -> Result<(), RegistryError> {
    fn boxed<W, A: Action<W> + 'static>(a: A) -> Result<Box<dyn Action<W>>, String> {
        Ok(Box::new(a))
    }
    let s = skills.clone();
    registry.register_action(approach::spec(), move |_| {
        boxed(approach::Approach { skills: s.clone() })
    })?;
    let s = skills.clone();
    registry.register_action(retract::spec(), move |_| {
        boxed(retract::Retract { skills: s.clone() })
    })?;
    let s = skills.clone();
    registry.register_action(roll::spec(), move |_| {
        boxed(roll::Roll { skills: s.clone() })
    })?;
    let s = skills.clone();
    registry.register_action(cut::spec(), move |_| boxed(cut::Cut::new(s.clone())))?;
    let s = skills;
    registry.register_action(slice::spec(), move |_| {
        boxed(slice::Slice { skills: s.clone() })
    })?;
    registry.register_action(reach_until_contact::spec(), |_| {
        boxed(reach_until_contact::ReachUntilContact::default())
    })?;
    registry.register_action(probe_material::spec(), |_| {
        boxed(probe_material::ProbeMaterial::default())
    })?;
    registry.register_action(measure_thickness::spec(), |_| {
        boxed(measure_thickness::MeasureThickness::default())
    })?;
    registry.register_action(recover::spec(), |_| boxed(recover::Recover::default()))?;
    registry.register_action(force_cut::spec(), |_| boxed(force_cut::ForceCut))?;
    registry.register_action(lookup_policy::spec(), |_| {
        boxed(lookup_policy::LookupPolicy)
    })?;
    registry.register_action(plan_slices::spec(), |_| boxed(plan_slices::PlanSlices))?;
    registry.register_action(to_world::spec(), |_| boxed(to_world::ToWorld))?;
    registry.register_action(near_surface::spec(), |_| boxed(near_surface::NearSurface))?;
    registry.register_action(monitor_cut::spec(), |_| {
        boxed(monitor_cut::MonitorCut::default())
    })?;
    registry.register_action(cut_event::spec(), |_| boxed(cut_event::CutEventCondition))?;
    Ok(())
}
