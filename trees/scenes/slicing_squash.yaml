# The slicing scene with one spaghetti squash in the cucumber's place: seed 001 could not cut it
# (Table 6.1), so the mission must fail with that reason, the knife parked.
extends: slicing_cucumber.yaml

items:
  - { food: spaghetti_squash, position: [-0.05, 0.0], yaw: 1.5708 }
