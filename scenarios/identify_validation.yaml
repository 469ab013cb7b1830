# Tracking on the identified plant of `identify_excitation` (the same +-30 % per-link perturbation,
# actuators, encoders and noise) along the paper's reference (eq. 75 and the arm sinusoids).
# As it stands, the controllers' nominal model is the description's; `cargo xtask sim
# identify_validation --nominal-params FITTED.yaml` runs them with the parameters `cargo xtask
# identify --out FITTED.yaml` fitted to the excitation log (docs/identification.md).
description: "Identification: tracking on the identified paper plant (+-30 % per link, noise)"
robot: paper
runs: [computed_torque, nn, computed_torque_nn]
duration: 100.0
plant_rate: 1000.0
controller_rate: 1000.0
seed: 18
start: { x: -5.0, y: -5.0, theta_deg: 0.0 }
sensors: { encoder_ppr: 6000, quadrature: 4, arm_noise_std: 0.0002 }
motor: { kind: ideal }
plant:
  perturbation: { fraction: 0.3, seed: 18 }
params:
  # The consistent wheels of the paper's scenarios (docs/results.md): spin inertia 0.001 kg m^2.
  iyy_wheel_r: 0.001
  iyy_wheel_l: 0.001
  ixx_wheel_r: 0.0005
  ixx_wheel_l: 0.0005
  izz_wheel_r: 0.0005
  izz_wheel_l: 0.0005
controller:
  # The NN tuning of the consistent scenarios (docs/results.md).
  k6: 0.1
  learning_rate: 10.0
  # Velocity estimates filtered over 1 ms instead of 20 ms: with 20 ms the estimates' lag, not the
  # model, limits the computed-torque tracking (docs/results.md, identification).
  velocity_filter: 0.001
