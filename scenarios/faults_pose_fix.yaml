# The faults that odometry alone cannot recover from, with an absolute pose sensor: a wheel slipping
# without traction (as in faults_actuators) and counters frozen for 0.2 s and 2 s (as in faults_sensors),
# on the experiment-like configuration of fig9_experiment. The pose sensor (a localisation system or
# motion capture) measures the axle midpoint at 5 Hz with 1 cm and 0.005 rad of noise, 0.1 s of latency
# and 2 % wild outliers (1 m, 1 rad off); the controller fuses it (controller/src/pose_fix.rs).
# faults_no_pose_fix is the same without the sensor; docs/results.md compares the two.
description: "Slip and frozen counters with an absolute pose fix (5 Hz, 1 cm, 0.1 s latency, 2 % outliers), fig. 9 configuration"
robot: paper
duration: 60.0
plant_rate: 1000.0
controller_rate: 100.0
runs: [feedback, nn]
start: { x: 0.0, y: 0.0, theta_deg: 0.0 }
sensors:
  encoder_ppr: 600
  quadrature: 4
  arm_noise_std: 0.001
  pose_fix: { rate: 5.0, noise: 0.01, heading_noise: 0.005, latency: 0.1, outliers: 0.02 }
motor: { kind: paper, gear_ratio: 10.0 }
reference:
  v: { bias: 1.1 }
  omega_deg: { bias: -5.7, amp: 28.0, freq: 0.5 }
  arm:
    - { amp: 1.0, freq: 0.698 }
    - { amp: 1.0, freq: 0.698, phase: 1.5707963267948966 }
params:
  # The wheels of fig9_experiment: spin inertia 0.001 kg m^2.
  iyy_wheel_r: 0.001
  iyy_wheel_l: 0.001
  ixx_wheel_r: 0.0005
  ixx_wheel_l: 0.0005
  izz_wheel_r: 0.0005
  izz_wheel_l: 0.0005
friction: { a0: 0.2, a1: 0.02, a2: 0.01 }
controller: { k6: 0.1, learning_rate: 10.0 }
faults:
  - { at: 10.0, duration: 0.3, kind: wheel_slip, wheel: right, traction: 0.0 }
  - { at: 20.0, duration: 0.2, kind: encoder_frozen, wheel: left }
  - { at: 30.0, duration: 2.0, kind: encoder_frozen, wheel: right }
  - { at: 45.0, duration: 0.2, kind: wheel_slip, wheel: left, traction: 0.0 }
