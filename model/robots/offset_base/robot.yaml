# A base whose axle midpoint sits behind AND beside the reference point (base_link's origin):
# a = (a_x, a_y) = (-0.2, 0.05) m, half-track l = 0.2 m. The left wheel's joint axis points
# along -y (wheel sign s_L = -1), the right one along +y (s_R = +1). A vertical prismatic lift
# gives one arm coordinate. The base's mass centre is off every axis and its inertia has
# off-diagonal terms, so no term of the model vanishes by symmetry.
name: offset_base
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: right_wheel_joint
  left_wheel: left_wheel_joint
  wheel_radius: 0.08
joints: [lift]
parameters: symbolic
