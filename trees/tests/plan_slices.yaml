# plan_slices on an item as locate_item reports it: a 20 cm cucumber along world y, 4 cm wide,
# cut into slices after a heel of one thickness; the knife lifts its width plus 2 cm clear.
name: plan_slices
blackboard:
  item: { centre: [0.4, 0.0, 0.04], axis: [0.0, 1.0, 0.0], length: 0.2, width: 0.04 }
  slices: 3
  thickness: 0.01
  cuts: []
  count: 0
  clearance: 0.0
tree:
  sequence:
    - plan_slices: { name: plan, item: $item, slices: $slices, thickness: $thickness, cuts: $cuts, count: $count, clearance: $clearance }
