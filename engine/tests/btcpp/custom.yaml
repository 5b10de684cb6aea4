# Imported from BehaviorTree.CPP XML tests/btcpp/custom.xml by `sous import`.
# Check it with `sous check`; nodes sous does not know are listed there.
name: Serve
tree:
  sequence_with_memory:
    - open_gripper: { width: 0.08 }
    - sequence:
        name: reach
        children:
          - approach_object: { name: approach, speed: 0.25, target: $plate }
          - is_object_grasped
    - script: { code: "passes = 3" }
    - subtree: { tree: wipe, passes: $passes, plate: $plate, wiped: $wiped }
    - parallel_all:
        max_failures: 1
        children:
          - always_success
subtrees:
  wipe:
    ports: { passes: in, plate: in, wiped: out }
    tree:
      sequence:
        - move_cloth: { passes: $passes, pose: $plate }
        - script: { code: "wiped = true" }
