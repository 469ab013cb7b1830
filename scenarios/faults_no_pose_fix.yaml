# faults_pose_fix without its pose sensor (odometry alone), for comparison: a wheel slipping without
# traction (as in faults_actuators) and counters frozen for 0.2 s and 2 s (as in faults_sensors), on the
# experiment-like configuration of fig9_experiment. docs/results.md compares the two.
description: "Slip and frozen counters, odometry alone (faults_pose_fix without its pose sensor), fig. 9 configuration"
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
