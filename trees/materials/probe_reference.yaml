# Reference knife presses for `probe_material`'s classifier, per metre of edge in contact:
# 1.5 mm past contact at 5 mm/s on one catalogue item of each food, laid across the blade of
# `trees/scenes/arm_knife.yaml`. Made by `sous materials calibrate`; re-measure for another knife or other foods.
depth: 0.0015
speed: 0.005
materials:
  - { material: apple, stiffness_per_m: 4.7170e4, hardness_per_m: 5.0252e1 }
  - { material: cucumber, stiffness_per_m: 9.2048e4, hardness_per_m: 4.6329e1 }
  - { material: tomato, stiffness_per_m: 1.2932e4, hardness_per_m: 2.6194e1 }
  - { material: tofu, stiffness_per_m: 3.7611e3, hardness_per_m: 1.2450e1 }
  - { material: lemon, stiffness_per_m: 3.4690e4, hardness_per_m: 5.9776e1 }
  - { material: banana, stiffness_per_m: 1.2935e4, hardness_per_m: 3.3271e1 }
  - { material: carrot, stiffness_per_m: 1.1961e5, hardness_per_m: 1.3297e2 }
  - { material: pear, stiffness_per_m: 5.4751e4, hardness_per_m: 3.1802e1 }
  - { material: kiwi, stiffness_per_m: 2.1392e4, hardness_per_m: 4.1162e1 }
  - { material: orange, stiffness_per_m: 1.9684e4, hardness_per_m: 3.5140e1 }
  - { material: salmon, stiffness_per_m: 5.0555e3, hardness_per_m: 1.4344e1 }
  - { material: bread, stiffness_per_m: 1.8762e3, hardness_per_m: 1.0889e1 }
  - { material: watermelon, stiffness_per_m: 4.9982e4, hardness_per_m: 7.4383e1 }
  - { material: chicken_breast, stiffness_per_m: 6.4067e3, hardness_per_m: 1.6619e1 }
  - { material: beef_steak, stiffness_per_m: 1.2471e4, hardness_per_m: 2.5002e1 }
  - { material: cheese, stiffness_per_m: 1.9142e4, hardness_per_m: 3.6794e1 }
  - { material: old_cheese, stiffness_per_m: 2.7864e4, hardness_per_m: 5.0829e1 }
  - { material: bell_pepper, stiffness_per_m: 7.4253e3, hardness_per_m: 1.7292e1 }
  - { material: broccoli, stiffness_per_m: 9.8793e3, hardness_per_m: 2.0069e1 }
  - { material: corn, stiffness_per_m: 6.5961e4, hardness_per_m: 1.0781e2 }
  - { material: old_banana, stiffness_per_m: 8.7316e3, hardness_per_m: 2.6789e1 }
  - { material: old_carrot, stiffness_per_m: 1.3758e5, hardness_per_m: 9.1437e1 }
  - { material: old_celery, stiffness_per_m: 1.6363e5, hardness_per_m: 1.7660e2 }
  - { material: old_cucumber, stiffness_per_m: 6.2124e4, hardness_per_m: 1.0504e2 }
  - { material: old_tomato, stiffness_per_m: 7.4446e3, hardness_per_m: 1.8411e1 }
  - { material: old_watermelon, stiffness_per_m: 6.6322e4, hardness_per_m: 7.1366e1 }
  - { material: onion, stiffness_per_m: 4.1770e4, hardness_per_m: 6.7839e1 }
  - { material: portobello_mushroom, stiffness_per_m: 5.8015e3, hardness_per_m: 1.3440e1 }
  - { material: zucchini, stiffness_per_m: 7.6708e4, hardness_per_m: 1.2567e2 }
