# Vendor-style quirk: inertial after visual (see tests/tests/vendor_quirks.rs).
name: quirk_inertial_after_visual
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.1
