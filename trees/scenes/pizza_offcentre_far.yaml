# Pizza mission from a ball 4 cm off the workspace centre (towards +x and −y): the planner
# steers the sheet back so that the 24 cm circle ends inside the 32 cm marker square.
extends: pizza_ball.yaml

dough:
  centre: [0.53, -0.028]
