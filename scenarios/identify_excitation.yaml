# Identification of the paper's robot: an excitation run whose log `cargo xtask identify` fits.
#
# The plant differs from the description by +-30 % per link (mass, centre of mass and inertia
# tensor each scaled by 1.3 or 0.7, signs from a seeded stream); the wheel encoders resolve the
# paper's 600 pulses x 4 behind the 10:1 gear (24 000 counts per wheel turn), the arm position
# sensors have 0.2 mrad of noise, the actuators are ideal torque sources (the paper's motors
# saturate on this reference), and there is no friction (`identify_excitation_friction` has it).
# The computed-torque controller with the description's (wrong) parameters tracks a reference that
# excites every base parameter: the vehicle's speed and turn rate and each arm joint a sinusoid of
# its own frequency (the controller's reference has one sinusoid per channel; the frequencies are
# incommensurate, so the joints' phases never repeat and the arm sweeps its configurations), inside
# the URDF's limits. The last quarter of the log is the validation trajectory (`identify
# --validation-fraction`, default 0.25).
description: "Identification: excitation of the paper's robot, plant +-30 % per link, noise"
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
