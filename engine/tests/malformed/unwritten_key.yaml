# A `$key` nothing writes and the blackboard lacks (a typo of an entry): the read would fail
# at run time, a fault a fallback would take for a decision.
blackboard: { target_diameter: 0.3 }
tree:
  sequence:
    - set_blackboard: { key: target, value: $target_diamter }
    - check: { expr: "target > 0.2 && passes < 40" }
