# Subtrees the slicing missions share (trees/slicing.yaml saws, trees/slicing_learned.yaml
# presses with a learned force policy): finding the board and the item, judging the material,
# seeing the board again.
# Units: metres, newtons, seconds; world frame, z up.
subtrees:
  # The board by its marker and the item on it, by vision. A frame that does not come, or a
  # marker something hides, is a sensing fault, not an answer: look again a second later, up
  # to five times.
  find_board_and_item:
    ports: { board_marker: in, board: out, item: out }
    tree:
      retry:
        name: look_again
        attempts: 5
        child:
          fallback:
            - sequence:
                - marker_pose: { name: find_board, id: $board_marker, level: true, pose: $board }
                - locate_item: { name: find_item, id: $board_marker, item: $item }
            - sequence:
                - wait: { name: wait_for_view, seconds: 1.0 }
                - always_failure
  # One press of the knife into the item, where no slice will be cut; the slicing amplitude
  # and height of the material it feels like (seed 001, Table 6.1), and that material's
  # reference hardness w (seed 000), whose firmness level picks a learned policy (seed 002).
  judge_material:
    # A stop on the way (the arm's reflex) clears, lifts and presses again, up to three times;
    # a verdict is not asked again: a material that cannot be sliced, or a press the
    # references cannot judge (another depth or speed), ends the judging at once.
    ports: { at: in, board: in, item: in, clearance: in, amplitude: out, height: out, reference_hardness: out }
    tree:
      retry:
        name: judge_attempts
        attempts: 3
        give_up_on: [not_sliceable, invalid_input]
        child:
          fallback:
            - sequence:
                - to_world: { name: probe_point, pose: $at, frame: $board, world: $probe_world }
                - approach: { name: above_probe, to: $probe_world, height: $clearance, tau: 2.0 }
                - probe_material: { name: press, depth: 0.0008, speed: 0.005, width: $item.width, colour: $item.colour, stiffness: $stiffness, hardness: $hardness, material: $material, amplitude: $amplitude, height: $height, reference_hardness: $reference_hardness }
                - retract: { name: probe_lift, height: $clearance }
            - sequence:
                - recover: { name: recover_probe }
                - retract: { name: lift_after_probe, height: $clearance }
                - always_failure
  # The board's pose before a cut, taken anew only when it moved: each frame's noise (0.3 mm
  # read level) would otherwise move every cut by as much. When the arm hides the marker,
  # park out of the camera's view and look again.
  see_board:
    ports: { board: inout, board_marker: in, park: in }
    tree:
      fallback:
        name: see_board
        children:
          - marker_pose: { name: board_now, id: $board_marker, level: true, hold: $board, pose: $board }
          - sequence:
              - approach: { name: park_to_see, to: $park, tau: 2.5 }
              - marker_pose: { name: board_again, id: $board_marker, level: true, hold: $board, pose: $board }
