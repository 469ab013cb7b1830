# faults_soak_1h with an absolute pose sensor (as in faults_pose_fix: 5 Hz, 1 cm, 0.1 s latency, 2 %
# outliers). One hour on the experiment-like configuration of fig9_experiment with a fault every 3 s: each of the
# twelve kinds recurs every 36 s (every: 36), staggered by 3 s. Run with
# `cargo xtask sim faults_soak_1h_pose_fix`; docs/results.md has its figures.
description: "1 h soak with a 5 Hz absolute pose fix: a fault every 3 s (every kind every 36 s), fig. 9 configuration"
robot: paper
duration: 3600.0
log_rate: 2.0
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
  - { at: 6.0, every: 36.0, duration: 0.0, kind: encoder_glitch, wheel: right, counts: 6000 }
  - { at: 9.0, every: 36.0, duration: 0.2, kind: encoder_frozen, wheel: left }
  - { at: 12.0, every: 36.0, duration: 0.2, kind: arm_nan, joint: 0 }
  - { at: 15.0, every: 36.0, duration: 0.2, kind: arm_inf, joint: 1 }
  - { at: 18.0, every: 36.0, duration: 0.3, kind: arm_stuck, joint: 0 }
  - { at: 21.0, every: 36.0, duration: 0.2, kind: time_backwards, offset: 0.5 }
  - { at: 24.0, every: 36.0, duration: 0.2, kind: time_forward, offset: 0.5 }
  - { at: 27.0, every: 36.0, duration: 0.05, kind: overrun }
  - { at: 30.0, every: 36.0, duration: 0.3, kind: motor_dead, wheel: right }
  - { at: 33.0, every: 36.0, duration: 0.5, kind: motor_saturated, wheel: left, duty: 0.3 }
  - { at: 36.0, every: 36.0, duration: 0.2, kind: wheel_slip, wheel: right, traction: 0.0 }
  - { at: 39.0, every: 36.0, duration: 1.0, kind: payload, link: link2, mass: 2.0 }
