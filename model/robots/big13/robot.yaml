# big13: the large benchmark robot (13 coordinates), in the style of a service robot
# such as TIAGo or Fetch: a differential base, a prismatic torso lift, a 7-DoF arm with the
# kinematics of a Franka Panda, and a 2-DoF pan-tilt head, all on the lifting torso.
# NQ = 3 (x, y, theta) + 1 + 7 + 2 = 13. Parameters are numeric (baked into the generated code).
name: big13
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_right_joint
  left_wheel: wheel_left_joint
joints:
  - torso_lift_joint
  - arm_joint1
  - arm_joint2
  - arm_joint3
  - arm_joint4
  - arm_joint5
  - arm_joint6
  - arm_joint7
  - head_pan_joint
  - head_tilt_joint
# The URDF is used as shipped: the passive casters and the gripper are locked (the mimic
# finger follows its leader), so they add no coordinate.
locked:
  caster_front_joint: 0
  caster_back_joint: 0
  arm_finger_joint1: 0.02
# arm_link5's principal moments (7.93e-3, 2.88e-2, 3.69e-2 kg m^2) violate I1 + I2 >= I3 by more than
# the loader repairs on its own, so its inertia is corrected here, the URDF left as shipped: the
# values are the nearest consistent inertia the loader's error message prints.
links:
  arm_link5:
    inertia: {ixx: 3.546185e-2, ixy: -2.070482e-3, ixz: -3.985004e-3, iyy: 2.944068e-2, iyz: 2.295007e-3, izz: 8.747975e-3}
parameters: numeric
gravity: 9.81
