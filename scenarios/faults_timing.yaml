# Timing faults on the experiment-like configuration of fig9_experiment: the sensor time stamp going
# backwards (a re-based clock) and jumping forward, each for 0.2 s, then missed control periods
# (overruns: the controller does not run and the last commands stay applied) of 3 and 20 periods.
description: "Timing faults: time stamp backwards and forward, overruns of 3 and 20 periods, on the fig. 9 configuration"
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
  - { at: 10.0, duration: 0.2, kind: time_backwards, offset: 0.5 }
  - { at: 18.0, duration: 0.2, kind: time_forward, offset: 0.5 }
  - { at: 26.0, duration: 0.03, kind: overrun }
  - { at: 34.0, duration: 0.2, kind: overrun }
  - { at: 42.0, duration: 1.0, kind: time_backwards, offset: 0.004 }
