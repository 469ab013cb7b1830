# The paper's section-5 numbers exactly as printed, I_w = 1 kg m^2 included: 2 I_w / r^2 = 800 kg of
# forward inertia against 12 kg of robot. With the paper's gains neither controller can bring the robot
# from (-5, -5) onto the reference within 100 s; this scenario shows it honestly.
description: "As printed (I_w = 1 kg m^2): friction, feedback and NN; does not track from (-5, -5)"
robot: paper
runs:
  - feedback
  - nn
  - { controller: nn, label: nn_paper_tuning, k6: 1.0, learning_rate: 1.0 }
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
friction: { a0: 0.2, a1: 0.02, a2: 0.01 }   # the paper's law on each wheel and arm joint
controller:
  # NN tuning (see docs/results.md): the paper's k6 = 1 with F = I caps the e-modification equilibrium
  # output near ||sigma||^2 / k6 ~ 6 N, below the 8.8 N of wheel friction; k6 = 0.1, F = 10 I removes it.
  k6: 0.1
  learning_rate: 10.0
