# planar2 (see robot.yaml) written without a URDF; it must load equal to robot.yaml.
name: corpus
base:
  link: base_link
  drive: differential
  right_wheel: wheel_r_joint
  left_wheel: wheel_l_joint
parameters: symbolic
gravity: 9.81
links:
  - name: base_link
    mass: 10
    com: {xyz: [0, 0, 0.1]}
    inertia: {ixx: 0.3, iyy: 0.4, izz: 0.5}
  - name: wheel_r
    mass: 0.5
    inertia: {ixx: 0.0013, iyy: 0.0025, izz: 0.0013}
    collision_radius: 0.1
  - name: wheel_l
    mass: 0.5
    inertia: {ixx: 0.0013, iyy: 0.0025, izz: 0.0013}
    collision_radius: 0.1
  - name: link1
    mass: 2
    com: {xyz: [0.25, 0, 0]}
    inertia: {ixx: 0.002, iyy: 0.05, izz: 0.05}
  - name: link2
    mass: 1.5
    com: {xyz: [0.2, 0, 0]}
    inertia: {ixx: 0.001, iyy: 0.03, izz: 0.03}
joints:
  - {name: wheel_r_joint, type: continuous, parent: base_link, child: wheel_r, origin: {xyz: [-0.1, -0.2, 0]}, axis: [0, 1, 0]}
  - {name: wheel_l_joint, type: continuous, parent: base_link, child: wheel_l, origin: {xyz: [-0.1, 0.2, 0]}, axis: [0, 1, 0]}
  - name: shoulder
    type: revolute
    parent: base_link
    child: link1
    origin: {xyz: [0, 0, 0.3]}
    axis: [0, -1, 0]
    limit: {lower: -3, upper: 3, effort: 50, velocity: 3}
  - name: elbow
    type: revolute
    parent: chassis
    child: link2
    origin: {xyz: [0.5, 0, 0]}
    axis: [0, -1, 0]
    limit: {lower: -3, upper: 3, effort: 30, velocity: 3}
