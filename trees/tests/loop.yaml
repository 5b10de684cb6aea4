# A loop over a literal list, one over a blackboard list guarded by a check, and one over an
# empty list that is skipped.
name: loop
blackboard:
  total: 0
  dishes: [plate, bowl, cup]
tree:
  sequence:
    - loop:
        name: each_number
        queue: [1, 2, 3]
        value: $n
        child: { script: { name: add, code: total = total + n } }
    - loop:
        name: each_dish
        queue: $dishes
        value: $dish
        child: { check: { name: not_a_knife, expr: 'dish != "knife"' } }
    - loop:
        name: nothing
        queue: []
        value: $unused
        if_empty: skipped
        child: always_failure
