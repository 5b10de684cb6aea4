# Reference knife presses for `probe_material`'s classifier: the mission's press (1.5 mm past
# contact at 5 mm/s with the 20 cm knife) on one item of each material, per metre of edge in
# contact. Placeholder values until calibrated on the simulated arm.
depth: 0.0015
speed: 0.005
materials:
  - { material: cucumber, stiffness_per_m: 2.9e5, hardness_per_m: 250.0 }
  - { material: tofu, stiffness_per_m: 3.8e3, hardness_per_m: 6.0 }
  - { material: potato, stiffness_per_m: 2.5e5, hardness_per_m: 375.0 }
