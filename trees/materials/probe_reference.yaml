# Reference knife presses for `probe_material`'s classifier, per metre of edge in contact:
# 0.8 mm past contact (a force of 0.5 N) at 5 mm/s on one catalogue item of each food,
# laid across the blade of `trees/scenes/arm_knife.yaml`.
# Made by `sous materials calibrate`; re-measure for another knife or other foods.
# width, section: the item pressed (the edge across it, m; its top flat or round),
# from which a press on an item of another width is predicted.
# reference_hardness_w: seed 000's w of the catalogue food (N), whose firmness level
# `lookup_policy` reads.
# colour: the item as `locate_item` sees it in the scene's camera (RGB, 0-255).
depth: 0.0008
speed: 0.005
threshold: 0.5
materials:
  - { material: apple, stiffness_per_m: 6.0472e4, hardness_per_m: 5.4177e1, reference_hardness_w: 3.3772e1, width: 8.0000e-2, section: round, colour: [200, 45, 40] }
  - { material: potato, stiffness_per_m: 5.4730e4, hardness_per_m: 5.0630e1, reference_hardness_w: 1.0336e2, width: 7.0000e-2, section: round, colour: [205, 170, 110] }
  - { material: cucumber, stiffness_per_m: 7.9657e4, hardness_per_m: 7.6057e1, reference_hardness_w: 3.1416e1, width: 4.0000e-2, section: round, colour: [45, 110, 40] }
  - { material: tomato, stiffness_per_m: 1.1794e4, hardness_per_m: 1.6073e1, reference_hardness_w: 1.0996e1, width: 7.0000e-2, section: round, colour: [200, 45, 40] }
  - { material: tofu, stiffness_per_m: 3.7148e3, hardness_per_m: 9.9638e0, reference_hardness_w: 1.8809e0, width: 7.0000e-2, section: flat, colour: [245, 238, 215] }
  - { material: lemon, stiffness_per_m: 2.9942e4, hardness_per_m: 3.2354e1, reference_hardness_w: 4.3982e1, width: 6.0000e-2, section: round, colour: [235, 215, 50] }
  - { material: banana, stiffness_per_m: 1.1929e4, hardness_per_m: 2.3780e1, reference_hardness_w: 9.7389e0, width: 3.6000e-2, section: round, colour: [235, 215, 50] }
  - { material: carrot, stiffness_per_m: 2.4898e5, hardness_per_m: 2.1213e2, reference_hardness_w: 1.3352e2, width: 3.0000e-2, section: round, colour: [240, 120, 30] }
  - { material: pear, stiffness_per_m: 5.3863e4, hardness_per_m: 5.0265e1, reference_hardness_w: 4.3197e1, width: 7.0000e-2, section: round, colour: [190, 200, 80] }
  - { material: kiwi, stiffness_per_m: 1.9216e4, hardness_per_m: 2.4460e1, reference_hardness_w: 1.1938e1, width: 5.0000e-2, section: round, colour: [120, 90, 50] }
  - { material: orange, stiffness_per_m: 1.6969e4, hardness_per_m: 1.9970e1, reference_hardness_w: 2.5918e1, width: 8.0000e-2, section: round, colour: [240, 120, 30] }
  - { material: salmon, stiffness_per_m: 4.9235e3, hardness_per_m: 1.1121e1, reference_hardness_w: 2.5078e0, width: 7.0000e-2, section: flat, colour: [250, 130, 100] }
  - { material: bread, stiffness_per_m: 1.6550e3, hardness_per_m: 9.6644e0, reference_hardness_w: 1.5625e0, width: 6.0000e-2, section: round, colour: [150, 95, 45] }
  - { material: watermelon, stiffness_per_m: 1.6404e5, hardness_per_m: 1.3651e2, reference_hardness_w: 3.7385e1, width: 7.0000e-2, section: flat, colour: [220, 60, 70] }
  - { material: chicken_breast, stiffness_per_m: 6.5846e3, hardness_per_m: 1.2435e1, reference_hardness_w: 3.1348e0, width: 7.0000e-2, section: flat, colour: [235, 190, 175] }
  - { material: beef_steak, stiffness_per_m: 1.2234e4, hardness_per_m: 1.6057e1, reference_hardness_w: 6.2696e0, width: 8.0000e-2, section: flat, colour: [130, 40, 55] }
  - { material: cheese, stiffness_per_m: 1.8863e4, hardness_per_m: 2.3167e1, reference_hardness_w: 8.3252e0, width: 6.0000e-2, section: flat, colour: [240, 200, 90] }
  - { material: old_cheese, stiffness_per_m: 2.7644e4, hardness_per_m: 3.1173e1, reference_hardness_w: 1.1310e1, width: 6.0000e-2, section: flat, colour: [240, 200, 90] }
  - { material: bell_pepper, stiffness_per_m: 7.0422e3, hardness_per_m: 1.1570e1, reference_hardness_w: 1.0989e1, width: 8.0000e-2, section: round, colour: [50, 140, 30] }
  - { material: broccoli, stiffness_per_m: 8.8481e3, hardness_per_m: 1.2516e1, reference_hardness_w: 1.6484e1, width: 9.0000e-2, section: round, colour: [60, 110, 50] }
  - { material: corn, stiffness_per_m: 5.5803e4, hardness_per_m: 5.4404e1, reference_hardness_w: 9.4248e1, width: 5.0000e-2, section: round, colour: [235, 215, 50] }
  - { material: frozen_lemon, stiffness_per_m: 2.7251e5, hardness_per_m: 1.7102e1, reference_hardness_w: 1.2252e2, width: 6.0000e-2, section: round, colour: [235, 215, 50] }
  - { material: old_banana, stiffness_per_m: 8.0955e3, hardness_per_m: 2.0359e1, reference_hardness_w: 6.2832e0, width: 3.6000e-2, section: round, colour: [235, 215, 50] }
  - { material: old_carrot, stiffness_per_m: 1.4004e5, hardness_per_m: 1.2926e2, reference_hardness_w: 9.2677e1, width: 3.0000e-2, section: round, colour: [240, 120, 30] }
  - { material: old_celery, stiffness_per_m: 2.1951e5, hardness_per_m: 1.9977e2, reference_hardness_w: 5.6549e1, width: 2.5000e-2, section: flat, colour: [150, 190, 110] }
  - { material: old_cucumber, stiffness_per_m: 5.3256e4, hardness_per_m: 5.4952e1, reference_hardness_w: 2.5133e1, width: 4.0000e-2, section: round, colour: [45, 110, 40] }
  - { material: old_tomato, stiffness_per_m: 6.7735e3, hardness_per_m: 1.2351e1, reference_hardness_w: 6.4403e0, width: 7.0000e-2, section: round, colour: [200, 45, 40] }
  - { material: old_watermelon, stiffness_per_m: 1.3178e5, hardness_per_m: 1.1111e2, reference_hardness_w: 3.3929e1, width: 7.0000e-2, section: flat, colour: [220, 60, 70] }
  - { material: onion, stiffness_per_m: 3.5201e4, hardness_per_m: 3.4016e1, reference_hardness_w: 3.2987e1, width: 8.0000e-2, section: round, colour: [150, 60, 110] }
  - { material: portobello_mushroom, stiffness_per_m: 5.2562e3, hardness_per_m: 9.0662e0, reference_hardness_w: 5.4945e0, width: 1.0000e-1, section: round, colour: [110, 85, 70] }
  - { material: spaghetti_squash, stiffness_per_m: 7.5831e4, hardness_per_m: 6.3353e1, reference_hardness_w: 1.2566e2, width: 1.2000e-1, section: round, colour: [250, 195, 40] }
  - { material: zucchini, stiffness_per_m: 6.4889e4, hardness_per_m: 6.3792e1, reference_hardness_w: 3.2987e1, width: 4.0000e-2, section: round, colour: [45, 110, 40] }
