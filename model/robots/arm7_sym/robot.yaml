# The 7-DoF spatial arm on a differential base of model/robots/arm7 (the same URDF, read from
# there), with symbolic parameters: the simulator can perturb its plant's inertial parameters and
# `cargo xtask identify` can fit them. The wheel radius comes from the wheel links' collision
# cylinders (0.09 m); the arm coordinates are every movable non-wheel joint in URDF order.
name: arm7_sym
urdf: ../arm7/robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
parameters: symbolic
