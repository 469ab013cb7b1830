# The robot of the paper's section 5 (Jang 2023): a differential-drive platform with a
# two-link arm. Values follow docs/design.md, section "The paper's scenario".
#
# Numbers that are not physically consistent, kept as printed because the generated
# model takes them as (symbolic) parameters and the simulator can swap in a consistent set:
#   - wheel spin inertia I_w = 1 kg m^2 on a 0.05 m wheel: a 0.5 kg disc of that radius has
#     m r^2 / 2 = 6.25e-4 kg m^2. With the paper's value, 2 I_w / r^2 = 800 kg of apparent
#     forward inertia, against 12 kg of actual mass.
#   - link inertias I1 = I2 = 1 kg m^2 for 1 kg links 0.051 m long: a slender rod has
#     m l^2 / 12 = 2.2e-4 kg m^2.
#   - I_p = 5 kg m^2 (about z) for a 10 kg platform is a 1.7 m square plate, much wider than
#     the 0.35 m track. Its x/y moments (2.6 kg m^2 each) are our choice: the plate's, so the
#     triangle inequality holds (2.6 + 2.6 >= 5).
#   - the wheels' diameter moments (0.5 kg m^2) are our choice: the thin-disc ratio to I_w.
#   - wheel masses (0.5 kg each) are our choice; the paper gives none.
# Arm joint axes (paper Fig. 2 and G2 = m2 g l2 sin(theta2), G1 = 0): joint1 turns about the
# vertical z axis (a turret, so gravity does no work on it); joint2 turns about the
# horizontal y axis of link 1, and link 2 hangs down along -z at theta2 = 0 with its centre
# of mass l2 = 0.051 m from the joint, which gives exactly G2 = +m2 g l2 sin(theta2).
# Reference point: base_link's origin, d = 0.001 m ahead of the axle (a_x = -0.001).
name: paper
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
  wheel_radius: 0.05
joints: [joint1, joint2]
parameters: symbolic
gravity: 9.81
