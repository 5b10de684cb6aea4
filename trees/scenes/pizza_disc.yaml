# Pizza mission from a flat disc 15 cm across (the default volume, 7.7 mm thick).
extends: pizza_ball.yaml

dough:
  shape: disc
  diameter: 0.15
