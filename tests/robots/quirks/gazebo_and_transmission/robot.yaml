# Vendor-style quirk: gazebo and transmission (see tests/tests/vendor_quirks.rs).
name: quirk_gazebo_and_transmission
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.1
