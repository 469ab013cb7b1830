# Sensor faults on the experiment-like configuration of fig9_experiment (100 Hz, 600 ppr x 4 encoders
# behind a 10:1 gear, PWM through the paper's motor, friction, arm sensor noise): encoder glitches and a
# frozen encoder on one wheel, NaN, inf and a stuck value on one arm joint. docs/faults.md says what the
# controller does about each; docs/results.md has the measured table.
description: "Sensor faults: encoder glitch and freeze, arm NaN / inf / stuck, on the fig. 9 configuration"
robot: paper
duration: 60.0
plant_rate: 1000.0
controller_rate: 100.0
runs: [feedback, nn]
start: { x: 0.0, y: 0.0, theta_deg: 0.0 }
sensors: { encoder_ppr: 600, quadrature: 4, arm_noise_std: 0.001 }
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
  - { at: 10.0, duration: 0.0, kind: encoder_glitch, wheel: right, counts: 6000 }
  - { at: 16.0, duration: 0.1, kind: encoder_glitch, wheel: left, counts: -3000 }
  - { at: 22.0, duration: 0.2, kind: encoder_frozen, wheel: left }
  - { at: 28.0, duration: 0.2, kind: arm_nan, joint: 0 }
  - { at: 34.0, duration: 0.2, kind: arm_inf, joint: 1 }
  - { at: 40.0, duration: 0.5, kind: arm_stuck, joint: 0 }
  - { at: 46.0, duration: 2.0, kind: encoder_frozen, wheel: right }
