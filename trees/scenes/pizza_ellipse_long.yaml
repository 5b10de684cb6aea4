# Pizza mission from a long oval, 20 × 8 cm (aspect 2.5), its long axis 52° off x the other way.
extends: pizza_ball.yaml

dough:
  shape: ellipse
  diameter: 0.20
  minor_diameter: 0.08
  yaw: -0.9
