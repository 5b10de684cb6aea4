# Dough rolling (seed 003): roll a lump of dough into a circle of `target_diameter`, closing
# the loop through the camera: measure → done? → plan a stroke along the shortest axis (toward
# its end further inside the target circle, at a gap that closes part of the deficit) →
# approach, roll forward, roll back, retract → park out of the camera's view → measure again.
# At the end, probe the thickness at the centre and across it with the hybrid
# force/position probe. Units: metres, newtons, seconds; world frame, z up.
name: dough_rolling
scene: scenes/pizza_ball.yaml
blackboard:
  target_diameter: 0.24
  # Largest relative axis deviation accepted: seed 003's bound is 5 %; the camera stops at 4 %
  # so that its own error (≈ 0.5 % on an axis) cannot carry the sheet past the bound.
  tolerance: 0.04
  bound: 0.05              # seed 003's bound: accepted when no stroke can do better
  target_thickness: 0.003  # m (seed 003: 3 mm)
  # The stroke's points are where the pin's underside rolls: its axis is one radius above.
  pin_radius: 0.025
  # The return pass rides 1.5 mm higher: it smooths, without pushing back toward the start
  # what the forward pass left above the gap.
  back_height: 0.0265
  # A quarter of the demonstrated speed: the dough's viscous push on the pin grows with speed,
  # and at half speed it lifted the pin 2 mm above its gap on the thick middle of the sheet.
  roll_tau: 4.0
  # Out of the camera's view, so the pin never hides the dough from it; tool pointing down.
  park: { position: [0.45, 0.42, 0.30], orientation: [0.0, 1.0, 0.0, 0.0] }
  # The probe reads the pin's axis height: the surface it rests on is the table + one radius.
  probe_floor: 0.025
  max_thickness: 0.006     # m: thicker than this at the centre means the rolling is not done
  out_of_strokes: false    # set when the planner finds no axis left to lengthen
# What the run is judged by: the dough model's truth against seed 003's bounds (the camera
# above stops at 4 % so that its own error stays inside them).
report:
  events: [ { node: roll_back, label: stroke } ]
  progress: [ { label: deviation, value: $deviation.shape_error, unit: percent } ]
  metrics:
    - { measure: dough.shape_error, target_diameter: $target_diameter, max: 0.05 }
    - { measure: dough.diameter, target_diameter: $target_diameter, target: $target_diameter, relative_tolerance: 0.05 }
    - { measure: dough.thickness_mean }
    - { measure: dough.thickness_std, max: 0.0003 }
    - { measure: events.count, label: stroke }
    - { measure: dough.volume_drift, abs_max: 0.01 }
    - { measure: arm.max_force }
tree:
  sequence:
    - approach: { name: park_first, to: $park, tau: 3.0 }
    - marker_visible: { name: sees_workspace, id: 0 }
    - repeat_until_success:
        name: rolling
        max_attempts: 120
        child:
          fallback:
            - dough_within_tolerance:
                name: done
                target_diameter: $target_diameter
                tolerance: $tolerance
                deviation: $deviation
            - if_then_else:
                name: stroke_or_stop
                children:
                  # A fresh frame: a stale `deviation` must never steer a stroke.
                  - plan_stroke: { name: plan, target_diameter: $target_diameter, target_thickness: $target_thickness, stroke: $stroke }
                  # Roll it, then fail, so that the loop measures again.
                  - sequence:
                      - subtree: { tree: roll_stroke, stroke: $stroke, height: $pin_radius, back_height: $back_height, tau: $roll_tau, park: $park }
                      - always_failure
                  # No stroke to plan: every axis already reaches the target, or every
                  # stroke left would carry a lobe further out, and a dough cannot be rolled
                  # smaller. Another attempt would measure the same thing: leave the loop.
                  # Within seed 003's bound that is the result; outside it `can_be_rolled`
                  # fails the mission with the planner's reason (a false check adds none).
                  - fallback:
                      - dough_within_tolerance:
                          name: good_enough
                          target_diameter: $target_diameter
                          tolerance: $bound
                          deviation: $deviation
                      - set_blackboard: { name: give_up, key: out_of_strokes, value: true }
    - check: { name: can_be_rolled, expr: "out_of_strokes == false" }
    - subtree:
        tree: thickness_check
        deviation: $deviation
        floor: $probe_floor
        max_thickness: $max_thickness
        thickness: $thickness_centre
    - approach: { name: park_last, to: $park, tau: 3.0 }
subtrees:
  roll_stroke:
    ports: { stroke: in, height: in, back_height: in, tau: in, park: in }
    tree:
      fallback:
        - sequence:
            # Above the stroke's start (beyond the dough's edge, or for a local stroke on the
            # dough inside a notch), then straight down: a pin swept in low would plough into
            # the dough's side.
            - approach: { name: to_stroke, to: $stroke, height: 0.06, tau: 2.5 }
            - approach: { name: set_down, to: $stroke, height: $height, tau: 1.5 }
            - roll: { name: roll_forward, stroke: $stroke, direction: forward, height: $height, tau: $tau }
            - roll: { name: roll_back, stroke: $stroke, direction: back, height: $back_height, tau: $tau }
            - retract: { name: lift, height: 0.06 }
            - approach: { name: park, to: $park, tau: 2.5 }
        # A stroke that fails part-way leaves the pin on the dough (perhaps stopped by the
        # force limit): clear the stop once the force has gone, lift the pin and park it out
        # of the camera's view before vision looks again, and still report the failure.
        - sequence:
            - recover: { name: recover_stop }
            - retract: { name: lift_after_failure, height: 0.06 }
            - approach: { name: park_after_failure, to: $park, tau: 2.5 }
            - always_failure
  # One thickness probe `offset` from the dough's centroid: above it, down onto the dough, back up.
  probe_at:
    ports: { deviation: in, offset: in, floor: in, thickness: out }
    tree:
      sequence:
        - approach: { name: above_probe, to: $deviation.centroid, offset: $offset, height: 0.06, tau: 2.0 }
        - measure_thickness: { name: probe, table_height: $floor, thickness: $thickness }
        - retract: { name: probe_lift, height: 0.06 }
  # The centre and four points half-way to the target rim (seed 003 probes points on the
  # sheet with the hybrid force/position controller).
  thickness_check:
    ports: { deviation: in, floor: in, max_thickness: in, thickness: out }
    tree:
      sequence:
        - subtree: { tree: probe_at, name: probe_centre, deviation: $deviation, offset: [0.0, 0.0, 0.0], floor: $floor, thickness: $thickness }
        - subtree: { tree: probe_at, name: probe_east, deviation: $deviation, offset: [0.06, 0.0, 0.0], floor: $floor, thickness: $t_east }
        - subtree: { tree: probe_at, name: probe_north, deviation: $deviation, offset: [0.0, 0.06, 0.0], floor: $floor, thickness: $t_north }
        - subtree: { tree: probe_at, name: probe_west, deviation: $deviation, offset: [-0.06, 0.0, 0.0], floor: $floor, thickness: $t_west }
        - subtree: { tree: probe_at, name: probe_south, deviation: $deviation, offset: [0.0, -0.06, 0.0], floor: $floor, thickness: $t_south }
        - check:
            name: thin_enough
            expr: "max(max(thickness, t_east), max(max(t_north, t_west), t_south)) <= max_thickness"
