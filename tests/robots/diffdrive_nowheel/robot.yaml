# Differential-drive base alone, written in YAML only (no URDF), for the closed-form test of
# docs/design.md "Reference models": the mass centre lies on the axle, the reference point
# (base_link's origin) d = 0.1 m ahead of it, half-track l = 0.15 m, r = 0.05 m.
# Wheels: massless and without inertia, so the model is the classic form without
# the wheel-spin terms (total mass 4 kg, I = 0.3 kg m^2 about the mass centre).
name: diffdrive_nowheel
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.05
parameters: symbolic
links:
  - name: base_link
    mass: 4.0
    com: {xyz: [-0.1, 0.0, 0.0]}
    inertia: {ixx: 0.1, iyy: 0.25, izz: 0.3}
  - name: wheel_r
    mass: 0.0
  - name: wheel_l
    mass: 0.0
joints:
  - name: wheel_r_joint
    type: continuous
    parent: base_link
    child: wheel_r
    origin: {xyz: [-0.1, -0.15, 0.0]}
    axis: [0, 1, 0]
  - name: wheel_l_joint
    type: continuous
    parent: base_link
    child: wheel_l
    origin: {xyz: [-0.1, 0.15, 0.0]}
    axis: [0, 1, 0]
