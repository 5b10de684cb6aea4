# A section the scene does not have (a typo of `camera`).
# Default pizza mission: a ball of dough in the middle of the workspace.
# Pizza cell: a Panda at the origin with a rolling pin, dough on the bare table inside the
# four workspace markers (centre (0.5, 0) m, 32 cm square), a camera 0.9 m above looking
# straight down. World frame: z up, metres, radians, seconds.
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
  rolling_pin: { radius: 0.025, length: 0.30, mass: 0.6, offset: 0.10 }

ft_sensor:
  force_noise_std: 0.05     # N
  torque_noise_std: 0.005   # N·m
  cutoff_hz: 30.0

limits:
  contact_force: 30.0       # N
  tcp_speed: 0.5            # m/s
  press_depth: 0.02         # m a setpoint may reach below the touching height
  approach_zone: 0.02       # m above the touching height where setpoints descend slowly
  approach_speed: 0.02      # m/s, fastest descent there
  workspace: { min: [0.15, -0.5, -0.05], max: [0.85, 0.5, 0.9] }

table: { top_z: 0.0, center: [0.4, 0.0], size: [1.2, 1.2], thickness: 0.05 }

camera:
  width: 640
  height: 480
  fx: 600.0
  fy: 600.0
  cx: 319.5
  cy: 239.5
  pose: { position: [0.5, 0.0, 0.9], rpy: [3.14159265, 0.0, 0.0] }
  noise_std: 2.0
  blur_px: 1.0
  exposure: 1.0

# 1.36e-4 m³ of dough: a 24 cm circle 3 mm thick (seed 003's target thickness).
dough:
  shape: ball
  centre: [0.5, 0.0]
  diameter: 0.13
  volume: 1.36e-4
camra: { width: 640 }
