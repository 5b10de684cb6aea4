# Pizza mission with less dough: a 1.2e-4 m³ ball, which makes a 22.6 cm circle 3 mm thick
# (the default 24 cm target would leave it 2.65 mm thin, and the volume probe fails the
# mission saying so): run it with `--set target_diameter=0.226`.
extends: pizza_ball.yaml

dough:
  diameter: 0.125
  volume: 1.2e-4
