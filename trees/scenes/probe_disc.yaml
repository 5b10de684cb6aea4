# Hardness cell: seed 000's reference hardness w is the force that presses a food 5 mm with a
# flat disc of 1 cm diameter. The default arm with that disc on the flange and a cutting board
# close to the base (the wrist's 12 N·m carries ≈ 130 N of vertical push at the flange's
# 88 mm offset; a shorter reach spares the shoulder). `sim::food::measure_hardness` puts one
# catalogue item on the board. World frame: z up, metres, radians, seconds.
seed: 7

arm:
  base: { position: [0.0, 0.0, 0.0] }
  # Franka's "ready" pose: flange at (0.307, 0, 0.590) m pointing down.
  initial_joints: [0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854]
  gains:
    translational: [1000.0, 1000.0, 1000.0]   # N/m
    rotational: [30.0, 30.0, 30.0]            # N·m/rad
    damping_ratio: 1.0
    nullspace: 2.0                            # N·m/rad

tool:
  disc_probe: { diameter: 0.01, length: 0.05, mass: 0.1, offset: 0.12 }

ft_sensor:
  force_noise_std: 0.05     # N
  torque_noise_std: 0.005   # N·m
  cutoff_hz: 30.0

limits:
  # A texture analyser's range rather than the kitchen's 30 N: the hardest catalogue foods
  # need over 100 N at 5 mm (carrot, frozen lemon, corn).
  contact_force: 250.0      # N
  tcp_speed: 0.5            # m/s
  press_depth: 0.02         # m a setpoint may reach below the touching height
  approach_zone: 0.05       # m above the touching height where setpoints descend slowly
  approach_speed: 0.02      # m/s, fastest descent there
  workspace: { min: [0.15, -0.5, -0.05], max: [0.85, 0.5, 0.9] }

table: { top_z: 0.0, center: [0.4, 0.0], size: [1.2, 1.2], thickness: 0.05 }

board:
  pose: { position: [0.35, 0.0, 0.02] }
  size: [0.35, 0.25, 0.02]
