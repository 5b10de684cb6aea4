# Pizza mission from an off-centre ball: 2 cm towards +x and −y from the workspace centre
# (further off, a 24 cm circle grown around the ball would leave the 32 cm marker square).
extends: pizza_ball.yaml

dough:
  centre: [0.52, -0.02]
