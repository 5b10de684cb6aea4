# Seed 002's policy lookup: the force policy learned for an item's firmness, picked from the
# shipped table (trees/materials/firmness.yaml) by level or by reference hardness w.
name: lookup_policy
blackboard: { w: 31.4, theta: [], level: 0 }
tree:
  sequence:
    - lookup_policy: { name: lookup, hardness: $w, theta: $theta, level: $level }
