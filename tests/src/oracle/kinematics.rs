//! The full kinematic tree q_f = (x, y, theta, phi_R, phi_L, q_r), forward kinematics and geometric Jacobians.
//!
//! The base link is carried by a virtual planar chain (prismatic along world X, prismatic along world Y,
//! revolute about world Z) whose two intermediate bodies are massless; the base frame origin sits at z = 0.
//! Every joint of `Robot::joints` becomes one body: the wheels take coordinates 3 and 4, the arm joints
//! 5.. in `Robot::arm_joints` order. A movable joint that is neither (not listed in the YAML) is held fixed
//! at zero, which is what leaving it out of the coordinates means.

use super::Error;
use super::params::Params;
use super::spatial::{plucker, rotation, spatial_inertia};
use codegen::description::{JointKind, Robot};
use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3, Vector6};

/// How a body moves relative to its joint frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// Rotation by the coordinate about the unit axis (joint frame).
    Revolute(Vector3<f64>),
    /// Translation by the coordinate along the unit axis (joint frame).
    Prismatic(Vector3<f64>),
    /// No coordinate: the body is rigidly attached at its joint frame.
    Fixed,
}

/// One rigid body of the full tree together with the joint that carries it.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Link name, or `planar_x` / `planar_y` for the virtual bodies.
    pub name: String,
    /// Parent body index (bodies are in topological order), `None` for the world.
    pub parent: Option<usize>,
    /// Joint frame orientation in the parent body frame (columns are the joint frame's axes).
    pub origin_rotation: Matrix3<f64>,
    /// Joint frame origin in the parent body frame, m.
    pub origin_translation: Vector3<f64>,
    /// The joint's motion.
    pub motion: Motion,
    /// Index of the joint coordinate in q_f.
    pub coord: Option<usize>,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes, kg m^2.
    pub inertia: Matrix3<f64>,
    /// Spatial inertia about the body frame origin (6x6), from the three fields above.
    pub spatial: Matrix6<f64>,
}

/// The full tree with its coordinate layout.
#[derive(Clone, Debug, PartialEq)]
pub struct Tree {
    /// Bodies in topological order: `planar_x`, `planar_y`, the base link, then one per robot joint.
    pub bodies: Vec<Body>,
    /// Number of full-tree coordinates NQ + 2.
    pub nqf: usize,
    /// Body indices of the (right, left) wheels.
    pub wheels: [usize; 2],
    /// Body index of the base link.
    pub base: usize,
    /// Body index carrying each coordinate of q_f.
    pub coord_body: Vec<usize>,
}

/// World pose of one body: rotation (columns are body axes in world) and origin, plus the world joint axis
/// and joint frame origin used by the Jacobian columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Body axes in world coordinates.
    pub rotation: Matrix3<f64>,
    /// Body frame origin in world coordinates, m.
    pub origin: Vector3<f64>,
    /// The joint axis in world coordinates (zero for fixed bodies).
    pub axis: Vector3<f64>,
}

impl Tree {
    /// Builds the full tree of `robot` with the inertial parameters `params` (indexed like `Robot::links`).
    pub fn new(robot: &Robot, params: &Params) -> Result<Tree, Error> {
        let nlinks = robot.links.len();
        let bad = |element: String, problem: &str| Error::Description {
            element,
            problem: problem.to_owned(),
        };
        if robot.base_link >= nlinks {
            return Err(bad("base_link".into(), "index out of range"));
        }
        for (role, w) in [
            ("right_wheel", robot.right_wheel),
            ("left_wheel", robot.left_wheel),
        ] {
            if w >= robot.joints.len() {
                return Err(bad(role.into(), "joint index out of range"));
            }
        }
        let nqf = 5 + robot.arm_joints.len();
        let virtual_body = |name: &str, parent, axis: Vector3<f64>, coord| Body {
            name: name.to_owned(),
            parent,
            origin_rotation: Matrix3::identity(),
            origin_translation: Vector3::zeros(),
            motion: Motion::Prismatic(axis),
            coord: Some(coord),
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
            spatial: Matrix6::zeros(),
        };
        let link_body = |link: usize, parent, coord| {
            let p = &params.links[link];
            Body {
                name: robot.links[link].name.clone(),
                parent: Some(parent),
                origin_rotation: Matrix3::identity(),
                origin_translation: Vector3::zeros(),
                motion: Motion::Revolute(Vector3::z()),
                coord,
                mass: p.mass,
                com: p.com,
                inertia: p.inertia,
                spatial: spatial_inertia(p.mass, &p.com, &p.inertia),
            }
        };
        let mut bodies = vec![
            virtual_body("planar_x", None, Vector3::x(), 0),
            virtual_body("planar_y", Some(0), Vector3::y(), 1),
            link_body(robot.base_link, 1, Some(2)),
        ];
        // body_of_link[l] is the body that carries link l, once placed.
        let mut body_of_link = vec![None; nlinks];
        body_of_link[robot.base_link] = Some(2);
        let mut wheels = [0; 2];
        for (j, joint) in robot.joints.iter().enumerate() {
            let element = format!("joint '{}'", joint.name);
            if joint.parent >= nlinks || joint.child >= nlinks {
                return Err(bad(element, "link index out of range"));
            }
            let parent = body_of_link[joint.parent]
                .ok_or_else(|| bad(element.clone(), "parent link not reached before this joint"))?;
            if body_of_link[joint.child].is_some() {
                return Err(bad(element, "child link already has a parent"));
            }
            let coord = if j == robot.right_wheel {
                Some(3)
            } else if j == robot.left_wheel {
                Some(4)
            } else {
                robot.arm_joints.iter().position(|&a| a == j).map(|k| 5 + k)
            };
            let norm = joint.axis.norm();
            if !(norm > 0.0 && norm.is_finite()) {
                return Err(bad(element, "joint axis is zero or not finite"));
            }
            let axis = joint.axis / norm;
            let mut body = link_body(joint.child, parent, coord);
            body.origin_rotation = joint.origin_rotation;
            body.origin_translation = joint.origin_translation;
            body.motion = match (coord, joint.kind) {
                (None, _) => Motion::Fixed,
                (Some(_), JointKind::Prismatic) => Motion::Prismatic(axis),
                (Some(_), JointKind::Revolute | JointKind::Continuous) => Motion::Revolute(axis),
            };
            if j == robot.right_wheel {
                wheels[0] = bodies.len();
            }
            if j == robot.left_wheel {
                wheels[1] = bodies.len();
            }
            body_of_link[joint.child] = Some(bodies.len());
            bodies.push(body);
        }
        if let Some(l) = body_of_link.iter().position(Option::is_none) {
            return Err(bad(
                format!("link '{}'", robot.links[l].name),
                "not connected to the base link",
            ));
        }
        let mut coord_body = vec![usize::MAX; nqf];
        for (b, body) in bodies.iter().enumerate() {
            if let Some(c) = body.coord {
                coord_body[c] = b;
            }
        }
        if coord_body.contains(&usize::MAX) {
            return Err(bad("arm_joints".into(), "a coordinate has no joint"));
        }
        Ok(Tree {
            bodies,
            nqf,
            wheels,
            base: 2,
            coord_body,
        })
    }

    /// The joint coordinate of body `b` in `q` (0 for fixed bodies).
    fn coordinate(&self, b: usize, q: &[f64]) -> f64 {
        self.bodies[b].coord.map_or(0.0, |c| q[c])
    }

    /// Motion subspace S_i of body `b` in its own frame (6-vector): (axis, 0) revolute, (0, axis) prismatic.
    pub fn subspace(&self, b: usize) -> Vector6<f64> {
        match self.bodies[b].motion {
            Motion::Revolute(a) => Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0),
            Motion::Prismatic(a) => Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z),
            Motion::Fixed => Vector6::zeros(),
        }
    }

    /// Plücker transform from the parent body frame to body `b`'s frame: iX_parent = X_J(q_i) X_T (6x6).
    pub fn parent_transform(&self, b: usize, q: &[f64]) -> Matrix6<f64> {
        let body = &self.bodies[b];
        let x_tree = plucker(&body.origin_rotation.transpose(), &body.origin_translation);
        let qi = self.coordinate(b, q);
        let x_joint = match body.motion {
            Motion::Revolute(a) => plucker(&rotation(&a, qi).transpose(), &Vector3::zeros()),
            Motion::Prismatic(a) => plucker(&Matrix3::identity(), &(a * qi)),
            Motion::Fixed => Matrix6::identity(),
        };
        x_joint * x_tree
    }

    /// World poses of all bodies at q_f (homogeneous composition, independent of the Plücker route).
    pub fn poses(&self, q: &[f64]) -> Vec<Pose> {
        let mut out: Vec<Pose> = Vec::with_capacity(self.bodies.len());
        for (b, body) in self.bodies.iter().enumerate() {
            let (r_parent, p_parent) = body
                .parent
                .map_or((Matrix3::identity(), Vector3::zeros()), |p| {
                    (out[p].rotation, out[p].origin)
                });
            let r_joint = r_parent * body.origin_rotation;
            let p_joint = p_parent + r_parent * body.origin_translation;
            let qi = self.coordinate(b, q);
            let pose = match body.motion {
                Motion::Revolute(a) => Pose {
                    rotation: r_joint * rotation(&a, qi),
                    origin: p_joint,
                    axis: r_joint * a,
                },
                Motion::Prismatic(a) => Pose {
                    rotation: r_joint,
                    origin: p_joint + r_joint * a * qi,
                    axis: r_joint * a,
                },
                Motion::Fixed => Pose {
                    rotation: r_joint,
                    origin: p_joint,
                    axis: Vector3::zeros(),
                },
            };
            out.push(pose);
        }
        out
    }

    /// Geometric Jacobians of a point fixed on body `b` at world position `point` (3 x NQf each):
    /// returns (J_v, J_w) with v_point = J_v qd_f and omega_b = J_w qd_f. Column of joint k on the path:
    /// revolute J_v = a_k x (point - o_k), J_w = a_k; prismatic J_v = a_k, J_w = 0.
    pub fn point_jacobian(
        &self,
        poses: &[Pose],
        b: usize,
        point: &Vector3<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut jv = DMatrix::zeros(3, self.nqf);
        let mut jw = DMatrix::zeros(3, self.nqf);
        let mut k = Some(b);
        while let Some(i) = k {
            let body = &self.bodies[i];
            if let Some(c) = body.coord {
                let a = poses[i].axis;
                match body.motion {
                    Motion::Revolute(_) => {
                        jv.set_column(c, &a.cross(&(point - poses[i].origin)));
                        jw.set_column(c, &a);
                    }
                    Motion::Prismatic(_) => jv.set_column(c, &a),
                    Motion::Fixed => {}
                }
            }
            k = body.parent;
        }
        (jv, jw)
    }
}
