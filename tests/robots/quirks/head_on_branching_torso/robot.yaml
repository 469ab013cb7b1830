# Vendor-style quirk: head on branching torso (see tests/tests/vendor_quirks.rs).
name: quirk_head_on_branching_torso
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.1
