# Slicing cell: the Panda with a 20 cm knife over a cutting board that lies anywhere within
# ±10 cm and ±20° of its nominal pose (drawn from the seed, as seed 000 §IV randomises the
# food's position), one cucumber across the board. World frame: z up, metres, radians, seconds.
seed: 1

arm:
  base: { position: [-0.05, 0.0, 0.0] }
  # 5 cm behind the world origin, so that a board placed nearest the arm (35 cm out, ±20°)
  # still leaves every cut of a round item clear of the elbow limit (j4 = −3.07 rad): at
  # 28 cm the knife lifted from the board folds the elbow within 0.01 rad of it.
  # Franka's "ready" pose: flange at (0.257, 0, 0.590) m pointing down.
  initial_joints: [0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854]
  # The sim's own chain dynamics (validated against Rapier's multibody to 0.01 mm of TCP
  # path, docs/architecture.md): the cell has no rigid obstacle, and the mission runs
  # 1.5× faster. `sous run --integrator rapier` steps Rapier's multibody instead.
  integrator: chain
  gains:
    translational: [1000.0, 1000.0, 1000.0]   # N/m
    rotational: [30.0, 30.0, 30.0]            # N·m/rad
    damping_ratio: 1.0
    nullspace: 2.0                            # N·m/rad

tool:
  knife: { length: 0.20, height: 0.04, thickness: 0.002, mass: 0.2, offset: 0.14 }

ft_sensor:
  force_noise_std: 0.05     # N
  torque_noise_std: 0.005   # N·m
  cutoff_hz: 30.0

limits:
  contact_force: 30.0       # N
  tcp_speed: 0.5            # m/s
  press_depth: 0.02         # m a setpoint may reach below the touching height
  approach_zone: 0.05       # m above the touching height where setpoints descend slowly
  approach_speed: 0.02      # m/s, fastest descent there
  workspace: { min: [0.15, -0.5, -0.05], max: [0.85, 0.5, 0.9] }

table: { top_z: 0.0, center: [0.4, 0.0], size: [1.2, 1.2], thickness: 0.05 }

board:
  pose: { position: [0.45, 0.0, 0.02] }
  size: [0.35, 0.25, 0.02]
  random_placement: { position: 0.10, yaw: 0.349 }   # ±10 cm, ±20°

# Across the board (its long axis along board y), clear of the board's marker at board x = +0.10.
items:
  - { food: cucumber, position: [-0.05, 0.0], yaw: 1.5708 }

camera:
  width: 640
  height: 480
  fx: 600.0
  fy: 600.0
  cx: 320.0
  cy: 240.0
  # Straight down over the board, 1 m above the table.
  pose: { position: [0.45, 0.0, 1.0], rpy: [3.14159265, 0.0, 0.0] }
  noise_std: 2.0
  blur_px: 1.0
  exposure: 1.0
  # The markers frame a 60 cm square around the board's nominal place, so a board placed
  # anywhere within its ±10 cm, ±20° never covers one (its corners reach 36 cm out).
  workspace: { centre: [0.45, 0.0], size: 0.60 }
