# Vendor-style quirk: passive casters (see tests/tests/vendor_quirks.rs).
name: quirk_passive_casters
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.1
locked:
  caster_swivel_joint:
  caster_wheel_joint: 0.4
