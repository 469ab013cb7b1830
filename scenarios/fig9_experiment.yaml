# Paper Fig. 9 (experiment), simulated: reference (77) v_r = 1.1 m/s, omega_r = -5.7 + 28 sin(t/2) deg/s,
# 100 Hz control loop, 600 pulses/turn encoders (x4 quadrature) behind a 10:1 gear, PWM duty commands
# through the paper's motor (20 mN m rated at 3000 rpm, 24 V), friction, arm sensor noise.
description: "Fig. 9: experiment reference (77), 100 Hz, encoders and PWM (consistent wheel inertia)"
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
  # Physically consistent wheels: spin inertia 0.001 kg m^2 (a 0.5 kg, 6.3 cm disc), diameter moments
  # half of it. The paper prints I_w = 1 kg m^2 (2 I_w / r^2 = 800 kg of forward inertia).
  iyy_wheel_r: 0.001
  iyy_wheel_l: 0.001
  ixx_wheel_r: 0.0005
  ixx_wheel_l: 0.0005
  izz_wheel_r: 0.0005
  izz_wheel_l: 0.0005
friction: { a0: 0.2, a1: 0.02, a2: 0.01 }   # the paper's law on each wheel and arm joint
controller:
  # NN tuning (see docs/results.md): the paper's k6 = 1 with F = I caps the e-modification equilibrium
  # output near ||sigma||^2 / k6 ~ 6 N, below the 8.8 N of wheel friction; k6 = 0.1, F = 10 I removes it.
  k6: 0.1
  learning_rate: 10.0
