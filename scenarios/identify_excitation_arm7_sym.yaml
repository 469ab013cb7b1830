# Identification of the symbolic 7-DoF robot (arm7's description with `parameters: symbolic`): an
# excitation run whose log `cargo xtask identify --robot arm7_sym` fits.
#
# The plant differs from the description by +-30 % per link (mass, centre of mass and inertia
# tensor each scaled by 1.3 or 0.7, signs from a seeded stream); 24 000 encoder counts per wheel
# turn, 0.2 mrad of arm position noise, ideal actuators, no friction. The computed-torque
# controller with the description's parameters tracks a reference that excites every base
# parameter: the vehicle's speed and turn rate and each of the seven joints a sinusoid of its own
# frequency (incommensurate, so the phases never repeat), inside the URDF's position limits and
# below its velocity limits (amp x freq <= 2.4 rad/s). The last quarter of the log is the
# validation trajectory.
description: "Identification: excitation of arm7_sym, plant +-30 % per link, noise"
robot: arm7_sym
runs: [computed_torque]
identification_log: true
duration: 60.0
plant_rate: 1000.0
controller_rate: 1000.0
log_rate: 20.0
seed: 18
start: { x: 0.0, y: 0.0, theta_deg: 0.0, arm: [1.5, 1.0, 1.5, 2.5, 1.5, -0.6, 1.5] }
sensors: { encoder_ppr: 6000, quadrature: 4, arm_noise_std: 0.0002 }
motor: { kind: ideal }
plant:
  perturbation: { fraction: 0.3, seed: 18 }
reference:
  start: [0.0, 0.0, 0.0]
  v: { bias: 0.1, amp: 0.4, freq: 0.6 }
  omega_deg: { amp: 30.0, freq: 0.8 }
  arm:
    - { amp: 1.5, freq: 0.7, phase: 1.5707963267948966 }
    - { amp: 1.0, freq: 0.9, phase: 1.5707963267948966 }
    - { amp: 1.5, freq: 1.1, phase: 1.5707963267948966 }
    - { bias: 1.5, amp: 1.0, freq: 1.3, phase: 1.5707963267948966 }
    - { amp: 1.5, freq: 1.2, phase: 1.5707963267948966 }
    - { bias: -1.8, amp: 1.2, freq: 1.45, phase: 1.5707963267948966 }
    - { amp: 1.5, freq: 1.6, phase: 1.5707963267948966 }
