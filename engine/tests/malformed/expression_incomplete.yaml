# An expression that parses as far as it goes but has an operator without its operand.
blackboard: { oven_temp: 200 }
tree:
  fallback:
    - check: { expr: "oven_temp >= " }
    - precondition: { if: "oven_temp = 180", child: always_success }
