# vendor11: 11 coordinates (x, y, theta, lift, four telescoping arm segments, wrist yaw, pitch,
# roll). The URDF is used as shipped; the head, the caster and the gripper are locked here.
name: vendor11
urdf: robot.urdf
base:
  link: base_link
  drive: differential
  right_wheel: joint_right_wheel
  left_wheel: joint_left_wheel
locked:
  caster_joint:
  joint_head_pan: 0
  joint_head_tilt: -0.5
  joint_finger_left: 0.2
parameters: symbolic
