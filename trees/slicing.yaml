# Slicing (seeds 000 and 001): cut the item on the board into `slices` slices of `thickness`.
# Park out of the camera's view → find the board by its marker and the item on it by vision →
# plan the cuts (a first one trims the item's end, then one per slice) → press the knife once
# into the item beyond the last cut to judge the material (seed 001: slicing amplitude and
# height per material) → for each cut: the board's marker again (the plan is kept relative to
# the board, so a board moved mid-mission is followed), above the cut, down until contact, saw
# with the slicing skill until the event monitor says the knife is through, one last draw along
# the board, lift → park.
# Units: metres, newtons, seconds; world frame, z up.
name: slicing
scene: scenes/slicing_cucumber.yaml
include: lib/slicing.yaml    # judge_material, see_board
blackboard:
  slices: 5
  thickness: 0.01            # m
  tolerance: 0.0015          # m: every slice within ±1.5 mm is what the report checks
  # Out of the camera's view, so the arm never hides the board from it; knife pointing down.
  park: { position: [0.45, 0.42, 0.30], orientation: [0.0, 1.0, 0.0, 0.0] }
  board_marker: 7
  max_force: 28.0            # N: the skills stop below the cell's 30 N limit
report:
  events: [ { node: cut_done, label: cut } ]     # heel trim + one cut per slice
  metrics:
    - { measure: slices.requested, slices: $slices }
    - { measure: slices.cut, slices: $slices }
    - { measure: slices.thickness_error, thickness: $thickness, max: $tolerance }
    - { measure: slices.thickness_mean, target: $thickness, tolerance: $tolerance }
    - { measure: slices.thickness_std }
    - { measure: slices.heel }
    - { measure: arm.max_force }
    - { measure: arm.energy }
    - { measure: time.running, kind: slice, key: cut_time_s, label_text: cutting time }
tree:
  sequence:
    - approach: { name: park_first, to: $park, tau: 3.0 }
    - subtree: { tree: find_board_and_item, board_marker: $board_marker, board: $board, item: $item }
    - plan_slices: { name: plan, item: $item, slices: $slices, thickness: $thickness, frame: $board, cuts: $cuts, count: $cut_count, probe: $probe_at, clearance: $clearance }
    - subtree: { tree: judge_material, name: judge, at: $probe_at, board: $board, item: $item, clearance: $clearance, amplitude: $amplitude, height: $height }
    - repeat:
        name: slicing
        count: $cut_count
        child:
          sequence:
            - pop_front: { name: next_cut, queue: $cuts, value: $cut }
            - subtree: { tree: cut_one, cut: $cut, board: $board, board_marker: $board_marker, park: $park, clearance: $clearance, amplitude: $amplitude, height: $height, max_force: $max_force }
    - approach: { name: park_last, to: $park, tau: 3.0 }
subtrees:
  # One cut: above it, down to the item, saw until the event monitor says through, lift. A
  # knife that slips along the item's skin would not cut where planned, and a stop (the force
  # limit, the arm's reflex) leaves the cut unfinished: clear the stop, lift and take that cut
  # again; the third failed attempt fails the mission with its reason.
  cut_one:
    ports: { cut: in, board: inout, board_marker: in, park: in, clearance: in, amplitude: in, height: in, max_force: in }
    tree:
      retry:
        name: cut_attempts
        attempts: 3
        child:
          fallback:
            - sequence:
                - subtree: { tree: see_board, board: $board, board_marker: $board_marker, park: $park }
                - to_world: { name: cut_point, pose: $cut, frame: $board, world: $cut_world }
                - approach: { name: above_cut, to: $cut_world, height: $clearance, tau: 2.0 }
                - parallel:
                    name: watched_cut
                    success_count: 1
                    children:
                      # Force and motion alone say what the knife is doing (seed 001 §5.3.2).
                      - monitor_cut: { name: monitor, event: $event }
                      # A board that slides while the knife is in the item carries the item
                      # off the cut line: stop this attempt, and the next one cuts where the
                      # board is now. A look that cannot see the whole marker (the arm over
                      # it) is no sign of a move: look again half a second later.
                      - repeat:
                          name: watch_board
                          count: -1
                          child:
                            sequence:
                              - wait: { name: between_looks, seconds: 0.5 }
                              - inverter: { child: { board_moved: { name: board_slid, reference: $board, level: true, threshold: 0.005, pose: $board_seen } } }
                      - sequence:
                          - reach_until_contact: { name: touch, speed: 0.01, threshold: 1.0, max_distance: 0.2, contact: $contact }
                          - reactive_fallback:
                              name: until_through
                              children:
                                # Through, as the monitor feels it, and the edge down on the
                                # board, as vision placed it. A soft item pushed through in one
                                # go (tofu) may give the monitor too little to read as an item
                                # before the board: the knife is on the board either way.
                                - sequence:
                                    - cut_event: { name: through, is: "through|on_board", event: $event }
                                    - near_surface: { name: on_board, surface: $board, within: 0.003 }
                                # Slicing actions, each `height` deeper and in the cut's plane
                                # (the arm's lag is not carried from stroke to stroke), until
                                # through. A knife still slipping along the skin when a stroke
                                # ends did not bite where planned: the attempt fails and the
                                # cut is taken again.
                                - sequence:
                                    - repeat:
                                        name: strokes
                                        count: 10
                                        child:
                                          sequence:
                                            - slice: { name: stroke, amplitude: $amplitude, height: $height, max_force: $max_force, plane: $cut_world }
                                            - inverter: { child: { cut_event: { name: slipping, is: slipping, event: $event } } }
                                    - always_failure: { name: not_through, reason: "ten slicing actions and the knife is not through to the board" }
                          # One more stroke along the board, pressing 3 mm into it: a blade
                          # that came down on one end of its edge (it leans a few tenths of a
                          # degree in the compliant wrist) is pressed level, and the skin
                          # still under the other end is cut too (a cook's last draw).
                          - slice: { name: last_draw, amplitude: $amplitude, height: 0.008, max_push: 8.0, max_force: $max_force, plane: $cut_world }
                - retract: { name: cut_done, height: $clearance, tau: 1.5, stiffness: 1500.0 }
            - sequence:
                - recover: { name: recover_stop }
                - retract: { name: lift_after_failure, height: $clearance }
                - always_failure
