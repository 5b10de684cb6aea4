# Subtrees the slicing missions share (trees/slicing.yaml saws, trees/slicing_learned.yaml
# presses with a learned force policy): judging the material, and seeing the board again.
# Units: metres, newtons, seconds; world frame, z up.
subtrees:
  # One press of the knife into the item, where no slice will be cut; the slicing amplitude
  # and height of the material it feels like (seed 001, Table 6.1), and that material's
  # reference hardness w (seed 000), whose firmness level picks a learned policy (seed 002).
  judge_material:
    ports: { at: in, board: in, item: in, amplitude: out, height: out, reference_hardness: out }
    tree:
      sequence:
        - to_world: { name: probe_point, pose: $at, frame: $board, world: $probe_world }
        - approach: { name: above_probe, to: $probe_world, height: 0.06, tau: 2.0 }
        - probe_material: { name: press, depth: 0.0008, speed: 0.005, width: $item.width, stiffness: $stiffness, hardness: $hardness, material: $material, amplitude: $amplitude, height: $height, reference_hardness: $reference_hardness }
        - retract: { name: probe_lift, height: 0.06 }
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
