# Pizza mission with more dough: 1.45e-4 m³ (3.2 mm over the 24 cm circle; the default
# ball holds 1.36e-4 m³).
extends: pizza_ball.yaml

dough:
  volume: 1.45e-4
