# Pizza mission from a nearly round oval, 15 × 12 cm (aspect 1.25), its long axis 75° off x.
extends: pizza_ball.yaml

dough:
  shape: ellipse
  diameter: 0.15
  minor_diameter: 0.12
  yaw: 1.3
