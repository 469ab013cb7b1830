# Tracking on the identified plant of `identify_excitation_arm7_sym` (the same +-30 % per-link
# perturbation, actuators, encoders and noise) along the default scenario's reference (the paper's
# vehicle reference from (-5 m, -5 m), each joint a sinusoid inside its limits). As it stands, the
# controllers' nominal model is the description's; `cargo xtask sim identify_validation_arm7_sym
# --nominal-params FITTED.yaml` runs them with the fitted parameters (docs/identification.md).
description: "Identification: tracking on the identified arm7_sym plant (+-30 % per link, noise)"
robot: arm7_sym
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
controller:
  # The default scenario's NN tuning.
  k6: 0.001
  learning_rate: 10.0
  vehicle_learning_rate: 50.0
  w_max: 100.0
  # Velocity estimates filtered over 1 ms instead of 20 ms (as identify_validation).
  velocity_filter: 0.001
