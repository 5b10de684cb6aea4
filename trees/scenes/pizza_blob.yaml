# Pizza mission from an irregular blob (seeded random outline); otherwise the default scene.
extends: pizza_ball.yaml

dough:
  shape: blob
  diameter: 0.14
  roughness: 0.25
  seed: 3
