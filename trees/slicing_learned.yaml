# Slicing with a learned force policy (seed 002) instead of sawing (seed 001): the same
# mission as slicing.yaml (find the board and the item, plan the cuts, press once to judge
# the material), but each cut presses the knife straight down with the force policy θ
# learned for the item's firmness level, read from the table of learned policies
# (trees/materials/firmness.yaml, `sous learn cut --table`) by the material's reference
# hardness, until the knife reaches the board; one draw along the board cuts what skin is
# left under the edge.
# Units: metres, newtons, seconds; world frame, z up.
name: slicing_learned
scene: scenes/slicing_cucumber.yaml
include: lib/slicing.yaml    # judge_material, see_board
blackboard:
  slices: 5
  thickness: 0.01            # m
  tolerance: 0.0015          # m: every slice within ±1.5 mm is what the report checks
  park: { position: [0.45, 0.42, 0.30], orientation: [0.0, 1.0, 0.0, 0.0] }
  board_marker: 7
  max_force: 28.0            # N: the last draw stops below the cell's 30 N limit
report:
  events: [ { node: cut_done, label: cut } ]
  metrics:
    - { measure: slices.requested, slices: $slices }
    - { measure: slices.cut, slices: $slices }
    - { measure: slices.thickness_error, thickness: $thickness, max: $tolerance }
    - { measure: slices.thickness_mean, target: $thickness, tolerance: $tolerance }
    - { measure: slices.thickness_std }
    - { measure: slices.heel }
    - { measure: arm.max_force }
    - { measure: arm.energy }
    - { measure: time.running, kind: force_cut, key: cut_time_s, label_text: cutting time }
tree:
  sequence:
    - approach: { name: park_first, to: $park, tau: 3.0 }
    - subtree: { tree: find_board_and_item, board_marker: $board_marker, board: $board, item: $item }
    - plan_slices: { name: plan, item: $item, slices: $slices, thickness: $thickness, frame: $board, cuts: $cuts, count: $cut_count, probe: $probe_at, clearance: $clearance }
    - subtree: { tree: judge_material, name: judge, at: $probe_at, board: $board, item: $item, clearance: $clearance, amplitude: $amplitude, height: $height, reference_hardness: $reference_hardness }
    - lookup_policy: { name: policy, hardness: $reference_hardness, theta: $theta, level: $firmness }
    - repeat:
        name: slicing
        count: $cut_count
        child:
          sequence:
            - pop_front: { name: next_cut, queue: $cuts, value: $cut }
            - subtree: { tree: press_one, cut: $cut, board: $board, board_marker: $board_marker, park: $park, clearance: $clearance, theta: $theta, amplitude: $amplitude, max_force: $max_force }
    - approach: { name: park_last, to: $park, tau: 3.0 }
subtrees:
  # One cut: above it, down to the item, the policy presses until the knife is on the board,
  # one draw along it, lift. A press that does not reach the board (it rose, ran out of time)
  # or a stop (the force limit, the arm's reflex): clear the stop, lift and take the cut
  # again; the third failed attempt fails the mission with its reason.
  press_one:
    ports: { cut: in, board: inout, board_marker: in, park: in, clearance: in, theta: in, amplitude: in, max_force: in }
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
                - reach_until_contact: { name: touch, speed: 0.01, threshold: 1.0, max_distance: 0.2, contact: $contact }
                - force_cut: { name: press_through, theta: $theta, board_height: $board.position.z }
                - slice: { name: last_draw, amplitude: $amplitude, height: 0.003, max_force: $max_force, plane: $cut_world }
                - retract: { name: cut_done, height: $clearance, tau: 1.5, stiffness: 1500.0 }
            - sequence:
                - recover: { name: recover_stop }
                - retract: { name: lift_after_failure, height: $clearance }
                - always_failure
