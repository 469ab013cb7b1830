# Vendor-style quirk: mimic finger (see tests/tests/vendor_quirks.rs).
name: quirk_mimic_finger
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.1
locked:
  finger_left_joint: 0.03
