//! The unvalidated tree both input routes (URDF and YAML alone) are translated into.
//!
//! Keeping one intermediate form means validation, lumping and assembly are
//! written once, so the two routes cannot drift apart.

use nalgebra::{Matrix3, Rotation3, Vector3};
use std::path::PathBuf;

/// Joint types as a description may spell them, including the ones we reject.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum RawKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl RawKind {
    /// The spelling used by URDF and by the YAML schema.
    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Continuous => "continuous",
            Self::Prismatic => "prismatic",
            Self::Fixed => "fixed",
            Self::Floating => "floating",
            Self::Planar => "planar",
            Self::Spherical => "spherical",
        }
    }
}

/// A link as written: inertia about the centre of mass in the inertial frame.
#[derive(Clone, Debug)]
pub(crate) struct RawLink {
    pub name: String,
    /// How errors refer to this link, e.g. `link 'arm' (line 12)`.
    pub element: String,
    pub mass: f64,
    pub com_xyz: [f64; 3],
    pub com_rpy: [f64; 3],
    /// ixx, ixy, ixz, iyy, iyz, izz.
    pub inertia: [f64; 6],
    /// Radius of the first collision cylinder (or sphere), if any.
    pub collision_radius: Option<f64>,
}

/// Position and velocity bounds as written.
#[derive(Copy, Clone, Debug)]
pub(crate) struct RawLimit {
    pub lower: f64,
    pub upper: f64,
    pub effort: f64,
    pub velocity: f64,
}

/// A joint as written.
#[derive(Clone, Debug)]
pub(crate) struct RawJoint {
    pub name: String,
    /// How errors refer to this joint, e.g. `joint 'elbow' (line 40)`.
    pub element: String,
    pub kind: RawKind,
    pub parent: String,
    pub child: String,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    pub axis: [f64; 3],
    pub limit: Option<RawLimit>,
    /// The joint this one mimics, when it has a `<mimic>` element.
    pub mimic: Option<RawMimic>,
    /// Set by `locked:` (or by a locked mimic leader): the joint's original kind and the
    /// position (rad or m) it is fixed at. The joint's kind is then [`RawKind::Fixed`].
    pub locked: Option<(RawKind, f64)>,
}

/// A `<mimic joint multiplier offset>` element: q = multiplier q_leader + offset.
#[derive(Clone, Debug)]
pub(crate) struct RawMimic {
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

/// All links and joints of one description, in file order.
#[derive(Clone, Debug)]
pub(crate) struct RawTree {
    /// The file the links and joints were read from (URDF, or the YAML itself).
    pub file: PathBuf,
    pub links: Vec<RawLink>,
    pub joints: Vec<RawJoint>,
}

/// URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll) (3 x 3).
///
/// Entries within 1e-12 of 0 or +-1 are snapped to those values: `rpy="1.5707963267948966 0 0"`
/// means a quarter turn, and the 6e-17 that cos(pi/2) leaves in f64 would otherwise keep
/// terms alive in the symbolic model (and in the emitted code) that are exactly zero.
pub(crate) fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2])
        .into_inner()
        .map(|v| {
            if v.abs() < 1e-12 {
                0.0
            } else if (v.abs() - 1.0).abs() < 1e-12 {
                v.signum()
            } else {
                v
            }
        })
}

/// The symmetric inertia matrix from its six independent entries (3 x 3, kg m^2).
pub(crate) fn inertia_matrix(i: [f64; 6]) -> Matrix3<f64> {
    let [ixx, ixy, ixz, iyy, iyz, izz] = i;
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// A 3-vector from an array.
pub(crate) fn vec3(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}
