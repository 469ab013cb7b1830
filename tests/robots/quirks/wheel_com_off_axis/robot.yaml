# Vendor-style quirk: wheel com off axis (see tests/tests/vendor_quirks.rs).
name: quirk_wheel_com_off_axis
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.1
