# Identification of the paper's robot with joint friction: `identify_excitation` with the paper's
# friction law and a viscous term on every joint, so that `cargo xtask identify` fits each joint's
# Coulomb and viscous coefficients beside the base parameters (it does whenever the log's plant has
# friction; samples with a joint slower than 0.05 rad/s, where it may stick, are left out).
#
# The plant differs from the description by +-30 % per link (mass, centre of mass and inertia
# tensor each scaled by 1.3 or 0.7, signs from a seeded stream); encoders, arm noise and actuators
# as in `identify_excitation`.
# The computed-torque controller with the description's (wrong) parameters tracks a reference that
# excites every base parameter: the vehicle's speed and turn rate and each arm joint a sinusoid of
# its own frequency (the controller's reference has one sinusoid per channel; the frequencies are
# incommensurate, so the joints' phases never repeat and the arm sweeps its configurations), inside
# the URDF's limits. The last quarter of the log is the validation trajectory (`identify
# --validation-fraction`, default 0.25).
description: "Identification: excitation of the paper's robot, plant +-30 % per link, friction, noise"
robot: paper
runs: [computed_torque]
identification_log: true
duration: 60.0
plant_rate: 1000.0
controller_rate: 1000.0
log_rate: 20.0
seed: 18
start: { x: 0.0, y: 0.0, theta_deg: 0.0, arm: [1.5, 1.0] }
sensors: { encoder_ppr: 6000, quadrature: 4, arm_noise_std: 0.0002 }
motor: { kind: ideal }
friction: { a0: 0.2, a1: 0.02, a2: 0.01, viscous: 0.01 }
plant:
  perturbation: { fraction: 0.3, seed: 18 }
reference:
  start: [0.0, 0.0, 0.0]
  v: { bias: 0.1, amp: 0.4, freq: 0.6 }
  omega_deg: { amp: 30.0, freq: 0.8 }
  arm:
    - { amp: 1.5, freq: 1.1, phase: 1.5707963267948966 }
    - { amp: 1.0, freq: 1.7, phase: 1.5707963267948966 }
params:
  # The consistent wheels of the paper's scenarios (docs/results.md): spin inertia 0.001 kg m^2.
  iyy_wheel_r: 0.001
  iyy_wheel_l: 0.001
  ixx_wheel_r: 0.0005
  ixx_wheel_l: 0.0005
  izz_wheel_r: 0.0005
  izz_wheel_l: 0.0005
