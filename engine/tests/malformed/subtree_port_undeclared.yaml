tree:
  subtree: { tree: roll, stroke: 1, speed: 0.1 }
subtrees:
  roll:
    ports: { stroke: in }
    tree: always_success
