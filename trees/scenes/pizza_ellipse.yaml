# Pizza mission from an elliptical start: a flat oval 18 × 10 cm, its long axis 30° off x.
extends: pizza_ball.yaml

dough:
  shape: ellipse
  diameter: 0.18
  minor_diameter: 0.10
  yaw: 0.52
