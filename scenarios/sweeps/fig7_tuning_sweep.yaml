# The tuning sweep behind docs/results.md ("NN tuning"): fig7_friction_nn with six (k6, F) pairs.
# Run: cargo xtask sim scenarios/sweeps/fig7_tuning_sweep.yaml
description: "Fig. 7 tuning sweep: k6 in {0.1, 0.01}, F in {1, 10, 50} I"
robot: paper
runs:
  - feedback
  - { controller: nn, label: nn_k6_0.1_F_1, k6: 0.1, learning_rate: 1.0 }
  - { controller: nn, label: nn_k6_0.1_F_10, k6: 0.1, learning_rate: 10.0 }
  - { controller: nn, label: nn_k6_0.1_F_50, k6: 0.1, learning_rate: 50.0 }
  - { controller: nn, label: nn_k6_0.01_F_1, k6: 0.01, learning_rate: 1.0 }
  - { controller: nn, label: nn_k6_0.01_F_10, k6: 0.01, learning_rate: 10.0 }
  - { controller: nn, label: nn_k6_0.01_F_50, k6: 0.01, learning_rate: 50.0 }
duration: 100.0
plant_rate: 1000.0
controller_rate: 1000.0
start: { x: -5.0, y: -5.0, theta_deg: 0.0 }
# Ideal actuators and fine encoders at 1 kHz stand in for the paper's continuous-time simulation.
sensors: { encoder_ppr: 250000, quadrature: 4 }
motor: { kind: ideal }
reference:
  # Paper eq. (75): v_r = 1 m/s, omega_r = -1 + 6 sin(0.0139 t) deg/s; arm sin(0.698 t), cos(0.698 t).
  v: { bias: 1.0 }
  omega_deg: { bias: -1.0, amp: 6.0, freq: 0.0139 }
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
