# Pizza mission from a rough blob: the outline wobbles by 35 % of its radius (seeded).
extends: pizza_ball.yaml

dough:
  shape: blob
  diameter: 0.14
  roughness: 0.35
  seed: 11
