# A planar two-link arm in the vertical x-z plane of a differential base, for the textbook
# closed forms (Spong, Hutchinson and Vidyasagar, ch. 7). Both joint axes are -y, so a
# positive angle turns link x towards +z: q1 is measured from the horizontal, q2 relative
# to link 1. l1 = 0.5 m, lc1 = 0.25 m, m1 = 2 kg, I1 = 0.05 kg m^2; l2 = 0.4 m, lc2 = 0.2 m,
# m2 = 1.5 kg, I2 = 0.03 kg m^2 (I about the mass centre, axis normal to the plane).
# inline.yaml describes the same robot without a URDF; both must load equal.
name: planar2
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
joints: [shoulder, elbow]
parameters: symbolic
gravity: 9.81
