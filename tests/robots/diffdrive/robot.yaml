# Differential-drive base alone, written in YAML only (no URDF), for the closed-form test of
# docs/design.md "Reference models": the mass centre lies on the axle, the reference point
# (base_link's origin) d = 0.1 m ahead of it, half-track l = 0.15 m, r = 0.05 m.
# Wheels: 0.3 kg, spin inertia I_w = 0.002 kg m^2 about their joint axis (+y), diameter
# moments 0.001 kg m^2, so the total mass is 4.6 kg and the wheel-spin terms are present.
name: diffdrive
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
    mass: 0.3
    inertia: {ixx: 0.001, iyy: 0.002, izz: 0.001}
  - name: wheel_l
    mass: 0.3
    inertia: {ixx: 0.001, iyy: 0.002, izz: 0.001}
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
