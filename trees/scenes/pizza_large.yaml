# Pizza mission with more dough: a 1.6e-4 m³ ball, which makes a 26 cm circle 3 mm thick
# (at the default 24 cm target it would stay 3.5 mm thick, and the volume probe fails the
# mission saying so): run it with `--set target_diameter=0.26`.
extends: pizza_ball.yaml

dough:
  diameter: 0.14
  volume: 1.6e-4
