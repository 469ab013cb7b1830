# Sensor, clock and actuator faults on arm7 (7 arm joints, 10 coordinates), on its default scenario
# (docs/results.md: ideal actuators, fine encoders, 1 kHz, friction): the injection is generic over the
# robot. arm7 is generated with numeric parameters, so it takes no payload fault.
description: "Faults on arm7: encoder glitch and freeze, arm NaN / stuck, clock, overrun, dead motor, slip"
robot: arm7
runs: [nn, computed_torque_nn]
duration: 100.0
plant_rate: 1000.0
controller_rate: 1000.0
start: { x: -5.0, y: -5.0, theta_deg: 0.0 }
sensors: { encoder_ppr: 250000, quadrature: 4 }
motor: { kind: ideal }
friction: { a0: 0.2, a1: 0.02, a2: 0.01 }
controller: { k6: 0.001, learning_rate: 10.0, vehicle_learning_rate: 50.0, w_max: 100.0 }
faults:
  - { at: 50.0, duration: 0.0, kind: encoder_glitch, wheel: right, counts: 500000 }
  - { at: 55.0, duration: 0.2, kind: encoder_frozen, wheel: left }
  - { at: 60.0, duration: 0.2, kind: arm_nan, joint: 3 }
  - { at: 70.0, duration: 0.2, kind: time_backwards, offset: 0.5 }
  - { at: 75.0, duration: 0.02, kind: overrun }
  - { at: 80.0, duration: 0.3, kind: motor_dead, wheel: right }
  - { at: 85.0, duration: 0.2, kind: wheel_slip, wheel: left, traction: 0.0 }
  - { at: 90.0, duration: 0.5, kind: motor_saturated, wheel: left, duty: 0.3 }
  - { at: 95.0, duration: 0.3, kind: arm_stuck, joint: 5 }
