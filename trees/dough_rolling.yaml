# Dough rolling (seed 003): roll a lump of dough into a circle of `target_diameter`, closing
# the loop through the camera: measure → done? → plan a stroke along the shortest axis (toward
# its end further inside the target circle, at a gap that closes part of the deficit) →
# approach, roll forward, roll back, retract → park out of the camera's view → measure again.
# Once the sheet covers most of the target, probe it: its volume decides whether the target
# thickness can be reached at all. At the end, probe the sheet again and check its mean
# thickness against the target. Units: metres, newtons, seconds; world frame, z up.
name: dough_rolling
scene: scenes/pizza_ball.yaml
blackboard:
  target_diameter: 0.24
  # Largest relative axis deviation accepted: seed 003's bound is 5 %; the camera stops at 4 %
  # so that its own error (≈ 0.5 % on an axis) cannot carry the sheet past the bound.
  tolerance: 0.04
  # When no stroke is left, the camera's last look is accepted within this: half a percent
  # inside seed 003's 5 % bound, for the camera's own error (≈ 0.3 % on most runs; 1.4 % below
  # the truth on one, where a thin rim spread beyond what the camera sees).
  accept: 0.045
  target_thickness: 0.0033 # m: seed 003's robot reached 3.3 ± 0.2 mm
  thickness_tolerance: 0.0002
  # The planner's model of the finished sheet (volume = target area × this) sets how hard a
  # stroke may thin it: tuned at 3 mm; 3.3 mm makes it plan gaps too high to close a deficit
  # (6 of 6 hardest seeds ran out of time), so the target the report checks is set apart.
  plan_thickness: 0.003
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
  # The probe reads the height of the point the pin touched (located along the pin by the
  # F/T torque) above the table top.
  table_top: 0.0
  out_of_strokes: false    # set when the planner finds no axis left to lengthen
  # The volume probe: once the camera sees this fraction of the target circle covered, the
  # five-point mean × the area seen is the sheet's volume within ≈ 10 %.
  coverage_for_volume: 0.6
  volume_probed: false
# What the run is judged by: the dough model's truth against seed 003's bounds (the camera
# above stops at 4 % so that its own error stays inside them).
report:
  events:
    - { node: roll_back, label: stroke }
    - { node: above_probe, label: probe }
    - { node: can_be_rolled, label: sheet }
  progress: [ { label: camera, value: $deviation.shape_error, unit: percent } ]
  metrics:
    - { measure: dough.shape_error, target_diameter: $target_diameter, max: 0.05 }
    # What the camera said at its last look, beside the truth above (not checked: the truth is).
    - { measure: value, value: $deviation.shape_error, unit: ratio, key: camera_shape_error, label_text: "shape error (camera)" }
    - { measure: dough.diameter, target_diameter: $target_diameter, target: $target_diameter, relative_tolerance: 0.05 }
    - { measure: dough.thickness_mean, target: $target_thickness, tolerance: $thickness_tolerance }
    - { measure: dough.thickness_std, max: 0.0003 }
    - { measure: value, value: $sheet_mean, key: probe_thickness_mean_m, label_text: "thickness, mean of the probes" }
    # The hybrid force/position probe against the dough model where it touched (located by
    # the F/T torque along the pin), as the sheet was before the final probes dented it.
    # Shown, not checked: a level pin rests on the crest of its line, and where it rests on
    # two the torque locates their middle (measured over 125 probes of 25 runs: 114 within
    # 0.1 mm, median 0.03 mm; up to 2.3 mm off where the pin rested on a rim).
    - { measure: dough.probe_error, reading: $t_centre, point: $p_centre, before: sheet, key: probe_error_centre_m, label_text: "probe − truth, centre" }
    - { measure: dough.probe_error, reading: $t_east, point: $p_east, before: sheet, key: probe_error_east_m, label_text: "probe − truth, east" }
    - { measure: dough.probe_error, reading: $t_north, point: $p_north, before: sheet, key: probe_error_north_m, label_text: "probe − truth, north" }
    - { measure: dough.probe_error, reading: $t_west, point: $p_west, before: sheet, key: probe_error_west_m, label_text: "probe − truth, west" }
    - { measure: dough.probe_error, reading: $t_south, point: $p_south, before: sheet, key: probe_error_south_m, label_text: "probe − truth, south" }
    - { measure: events.count, label: stroke }
    - { measure: dough.volume_drift, abs_max: 0.01 }
    - { measure: arm.max_force }
tree:
  # Whatever fails, the pin ends parked out of the camera's view, off the dough.
  try_catch:
    name: mission
    children:
      - approach: { name: park_first, to: $park, tau: 3.0 }
      - marker_visible: { name: sees_workspace, id: 0 }
      # Rolling moves dough, never makes it: once the sheet covers most of the target circle,
      # five probes and the camera's area give its volume, and a target that volume cannot make
      # fails the mission then, saying what to change, instead of rolling for an hour.
      - reactive_sequence:
          name: roll_while_feasible
          children:
            - dough_volume_fits:
                name: volume_fits
                probed: $volume_probed
                deviation: $probed_deviation
                thickness: $early_mean
                target_diameter: $target_diameter
                target_thickness: $target_thickness
                tolerance: $thickness_tolerance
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
                          - plan_stroke: { name: plan, target_diameter: $target_diameter, target_thickness: $plan_thickness, stroke: $stroke }
                          # Roll it, then fail, so that the loop measures again.
                          - sequence:
                              - sequence:
                                  name: volume_probe
                                  _skip_if: "volume_probed || deviation.area < coverage_for_volume * 0.7854 * target_diameter * target_diameter"
                                  children:
                                    - subtree: { tree: probe_sheet, name: probe_for_volume, deviation: $deviation, floor: $table_top, mean: $early_mean }
                                    # The area the probes go with: the camera's, before they ran.
                                    - set_blackboard: { name: keep_area, key: probed_deviation, value: $deviation }
                                    - set_blackboard: { name: volume_probed_once, key: volume_probed, value: true }
                              - subtree: { tree: roll_stroke, stroke: $stroke, height: $pin_radius, back_height: $back_height, tau: $roll_tau, park: $park }
                              - always_failure
                          # No stroke to plan: every axis already reaches the target, or every
                          # stroke left would carry a lobe further out, and a dough cannot be rolled
                          # smaller. Another attempt would measure the same thing: leave the loop.
                          # Within `accept` that is the result; outside it `can_be_rolled`
                          # fails the mission with the planner's reason (a false check adds none).
                          - fallback:
                              - dough_within_tolerance:
                                  name: good_enough
                                  target_diameter: $target_diameter
                                  tolerance: $accept
                                  deviation: $deviation
                              - set_blackboard: { name: give_up, key: out_of_strokes, value: true }
      - check: { name: can_be_rolled, expr: "out_of_strokes == false" }
      # Seed 003's loop ends when shape and thickness are right: the shape by the camera above,
      # the thickness here, by the probes' mean.
      - subtree:
          tree: probe_sheet
          name: final_probes
          deviation: $deviation
          floor: $table_top
          mean: $sheet_mean
          t_centre: $t_centre
          t_east: $t_east
          t_north: $t_north
          t_west: $t_west
          t_south: $t_south
          p_centre: $p_centre
          p_east: $p_east
          p_north: $p_north
          p_west: $p_west
          p_south: $p_south
      - check:
          name: thickness_in_band
          expr: "sheet_mean >= target_thickness - thickness_tolerance && sheet_mean <= target_thickness + thickness_tolerance"
      - approach: { name: park_last, to: $park, tau: 3.0 }
      - sequence:
          name: clean_up
          children:
            - recover: { name: recover_at_end }
            - retract: { name: lift_at_end, height: 0.06 }
            - approach: { name: park_at_end, to: $park, tau: 3.0 }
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
    ports: { deviation: in, offset: in, floor: in, thickness: out, point: out }
    tree:
      sequence:
        - approach: { name: above_probe, to: $deviation.centroid, offset: $offset, height: 0.06, tau: 2.0 }
        - measure_thickness: { name: probe, table_height: $floor, threshold: 0.5, thickness: $thickness, point: $point }
        - retract: { name: probe_lift, height: 0.06 }
  # The centre and four points half-way to the target rim (seed 003 probes points on the
  # sheet with the hybrid force/position controller), and their mean.
  probe_sheet:
    ports:
      { deviation: in, floor: in, mean: out, t_centre: out, t_east: out, t_north: out, t_west: out,
        t_south: out, p_centre: out, p_east: out, p_north: out, p_west: out, p_south: out }
    tree:
      sequence:
        - subtree: { tree: probe_at, name: probe_centre, deviation: $deviation, offset: [0.0, 0.0, 0.0], floor: $floor, thickness: $t_centre, point: $p_centre }
        - subtree: { tree: probe_at, name: probe_east, deviation: $deviation, offset: [0.06, 0.0, 0.0], floor: $floor, thickness: $t_east, point: $p_east }
        - subtree: { tree: probe_at, name: probe_north, deviation: $deviation, offset: [0.0, 0.06, 0.0], floor: $floor, thickness: $t_north, point: $p_north }
        - subtree: { tree: probe_at, name: probe_west, deviation: $deviation, offset: [-0.06, 0.0, 0.0], floor: $floor, thickness: $t_west, point: $p_west }
        - subtree: { tree: probe_at, name: probe_south, deviation: $deviation, offset: [0.0, -0.06, 0.0], floor: $floor, thickness: $t_south, point: $p_south }
        - script: { name: probe_mean, code: "mean = (t_centre + t_east + t_north + t_west + t_south) / 5.0" }
