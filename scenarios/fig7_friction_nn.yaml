# Paper section 5, Fig. 7: friction on, NN compensation against the feedback controller (same plant).
# Physically consistent variant: wheel spin inertia 0.001 kg m^2 (the paper prints 1 kg m^2, which adds
# 2 I_w / r^2 = 800 kg of forward inertia; see as_printed_friction.yaml). Everything else is the paper's.
# Ideal actuators and fine encoders at 1 kHz stand in for the paper's continuous-time simulation.
description: "Fig. 7: friction, NN compensation vs feedback (consistent wheel inertia)"
duration: 100.0
plant_rate: 1000.0
controller_rate: 1000.0
runs: [feedback, nn]
params:
  iyy_wheel_r: 0.001
  iyy_wheel_l: 0.001
  ixx_wheel_r: 0.0005
  ixx_wheel_l: 0.0005
  izz_wheel_r: 0.0005
  izz_wheel_l: 0.0005
start: { x: -5.0, y: -5.0, theta_deg: 0.0 }
friction: { a0: 0.2, a1: 0.02, a2: 0.01 }
sensors: { encoder_ppr: 250000, quadrature: 4 }
motor: { kind: ideal }
reference:
  v: { bias: 1.0 }
  omega_deg: { bias: -1.0, amp: 6.0, freq: 0.0139 }
  arm:
    - { amp: 1.0, freq: 0.698 }
    - { amp: 1.0, freq: 0.698, phase: 1.5707963267948966 }
