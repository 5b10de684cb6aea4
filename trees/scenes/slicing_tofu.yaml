# The slicing scene with one tofu item in the cucumber's place.
extends: slicing_cucumber.yaml

items:
  - { food: tofu, position: [-0.05, 0.0], yaw: 1.5708 }
