# A 7-DoF spatial arm on a differential base, numbers baked in (parameters: numeric).
# The wheel radius comes from the wheel links' collision cylinders (0.09 m); the arm
# coordinates are every movable non-wheel joint in URDF order (joint1 .. joint7).
name: arm7
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
parameters: numeric
