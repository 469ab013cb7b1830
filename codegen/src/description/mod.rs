//! The validated, internal description of a wheeled mobile manipulator.
//!
//! Both input routes (YAML pointing at a URDF, and YAML alone) produce this one
//! [`Robot`]. Fixed joints are already lumped away: every [`Joint`] here moves.

use nalgebra::{Matrix3, Vector3};
use std::path::PathBuf;

/// Whether inertial parameters and the wheel radius stay named symbols.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ParamMode {
    /// Named symbols whose defaults are the description's values.
    Symbolic,
    /// Numbers baked into the generated code.
    Numeric,
}

/// The kind of a movable joint.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about `axis` with limits.
    Revolute,
    /// Rotation about `axis` without limits.
    Continuous,
    /// Translation along `axis`.
    Prismatic,
}

/// Joint limits as given in the URDF (radians or metres, N m or N, rad/s or m/s).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Limit {
    /// Lower position bound.
    pub lower: f64,
    /// Upper position bound.
    pub upper: f64,
    /// Effort bound.
    pub effort: f64,
    /// Velocity bound.
    pub velocity: f64,
}

/// A rigid body after lumping, its inertia expressed in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// URDF link name (the name of the surviving link after lumping).
    pub name: String,
    /// Mass in kg (0 for a massless link).
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, link-frame axes, kg m^2.
    pub inertia: Matrix3<f64>,
}

/// A movable joint between two links.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Index of the parent link in [`Robot::links`].
    pub parent: usize,
    /// Index of the child link in [`Robot::links`].
    pub child: usize,
    /// Rotation of the joint frame relative to the parent link frame
    /// (fixed joints on the path already composed in).
    pub origin_rotation: Matrix3<f64>,
    /// Position of the joint frame origin in the parent link frame, m.
    pub origin_translation: Vector3<f64>,
    /// Unit joint axis in the joint frame.
    pub axis: Vector3<f64>,
    /// Limits, when the URDF gives them.
    pub limit: Option<Limit>,
}

/// A validated robot description.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// Module name of the generated model (a Rust identifier).
    pub name: String,
    /// The YAML file this came from.
    pub source: PathBuf,
    /// Symbolic or numeric inertial parameters.
    pub parameters: ParamMode,
    /// Gravitational acceleration along -z, m/s^2.
    pub gravity: f64,
    /// Links after lumping; `links[base_link]` is the tree root.
    pub links: Vec<Link>,
    /// Movable joints, each parent link reached before its child (topological order).
    pub joints: Vec<Joint>,
    /// Index of the base link, whose frame's planar pose is (x, y, theta).
    pub base_link: usize,
    /// Index in [`Robot::joints`] of the right driven wheel's joint.
    pub right_wheel: usize,
    /// Index in [`Robot::joints`] of the left driven wheel's joint.
    pub left_wheel: usize,
    /// Wheel radius, m.
    pub wheel_radius: f64,
    /// Indices in [`Robot::joints`] of the arm coordinates q_r, in coordinate order.
    pub arm_joints: Vec<usize>,
    /// Non-fatal findings (triangle inequality, non-axisymmetric wheels), with numbers.
    pub warnings: Vec<String>,
}
