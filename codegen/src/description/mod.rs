//! The validated, internal description of a wheeled mobile manipulator.
//!
//! Both input routes (YAML pointing at a URDF, and YAML alone) produce this one
//! [`Robot`]. Fixed joints are already lumped away: every [`Joint`] here moves.

mod assemble;
mod lump;
mod raw;
mod repair;
#[cfg(test)]
mod tests;
mod urdf;
mod validate;
mod yaml;

use crate::Error;
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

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
    /// Every repair and lock the loader applied (overrides, snapped rpy, projected inertias,
    /// symmetrized wheels, locked joints) and non-fatal findings, one line each, with numbers.
    pub warnings: Vec<String>,
}

/// Gravitational acceleration when the YAML gives none, m/s^2.
pub const DEFAULT_GRAVITY: f64 = 9.81;

/// Loads and validates the description at `yaml_path` (YAML pointing at a URDF, or YAML alone).
///
/// Fixed joints are lumped into their parents by the parallel-axis theorem
/// (m = sum m_i, c = sum m_i c_i / m, I = sum R_i I_i R_i^T + m_i (|d_i|^2 1 - d_i d_i^T)),
/// the tree is re-rooted at `base.link`, and the wheels, wheel radius and arm
/// coordinates are resolved. Every problem is an [`Error`] naming the file, the
/// element and the problem. The YAML's overrides and locks are applied first; rounding artefacts
/// of shipped URDFs are repaired; each repair and lock becomes one line of [`Robot::warnings`].
pub fn load(yaml_path: &Path) -> Result<Robot, Error> {
    let (common, mut tree) = match yaml::parse(yaml_path)? {
        yaml::Parsed::Urdf(common, urdf_path) => {
            if !urdf_path.is_file() {
                return Err(Error::Io {
                    path: urdf_path,
                    reason: format!(
                        "urdf file named by {} does not exist or is not a file",
                        yaml_path.display()
                    ),
                });
            }
            (common, urdf::read(&urdf_path)?)
        }
        yaml::Parsed::Inline(common, tree) => (common, tree),
    };
    validate::module_name(yaml_path, &common.name)?;
    // The only drive today; the match makes a new variant a compile error here.
    match common.base.drive {
        yaml::Drive::Differential => {}
    }
    let gravity = common.gravity.unwrap_or(DEFAULT_GRAVITY);
    if !gravity.is_finite() {
        return Err(Error::invalid(
            yaml_path,
            "gravity",
            format!("must be finite, found {gravity}"),
        ));
    }
    let urdf_route = tree.file != yaml_path;
    let mut warnings = Vec::new();
    repair::overrides(yaml_path, &mut tree, &common, &mut warnings)?;
    validate::raw(&tree)?;
    repair::rounded_rpy(&mut tree, &mut warnings);
    repair::locks(yaml_path, &mut tree, &common, &mut warnings)?;
    repair::inertias(&mut tree, urdf_route, &mut warnings)?;
    let base = assemble::find_link(yaml_path, &tree, "base.link", &common.base.link)?;
    let mut lumped = lump::lump(&tree, base)?;
    let resolved = assemble::resolve(yaml_path, &tree, &mut lumped, &common)?;
    check_moving_mass(&tree, &lumped, [resolved.right_wheel, resolved.left_wheel])?;
    warnings.extend(resolved.warnings);
    Ok(Robot {
        name: common.name,
        source: yaml_path.to_path_buf(),
        parameters: match common.parameters {
            yaml::ParamKey::Symbolic => ParamMode::Symbolic,
            yaml::ParamKey::Numeric => ParamMode::Numeric,
        },
        gravity,
        links: lumped.links,
        joints: lumped.joints,
        base_link: 0,
        right_wheel: resolved.right_wheel,
        left_wheel: resolved.left_wheel,
        wheel_radius: resolved.wheel_radius,
        arm_joints: resolved.arm_joints,
        warnings,
    })
}

/// An arm joint whose whole subtree has neither mass nor inertia makes M singular: reject it.
/// Wheels are exempt: their spin is folded away, so massless wheels are a valid model.
fn check_moving_mass(
    tree: &raw::RawTree,
    lumped: &lump::Lumped,
    wheels: [usize; 2],
) -> Result<(), Error> {
    // Joints are topological, so a reverse sweep accumulates each subtree onto its parent.
    let mut carried: Vec<f64> = lumped
        .links
        .iter()
        .map(|l| l.mass + l.inertia.trace())
        .collect();
    for j in lumped.joints.iter().rev() {
        carried[j.parent] += carried[j.child];
    }
    for (k, j) in lumped.joints.iter().enumerate() {
        if carried[j.child] <= 0.0 && !wheels.contains(&k) {
            let raw = &tree.joints[lumped.raw_joint[k]];
            let problem = "moves no mass or inertia (the mass matrix would be singular)".to_owned();
            return Err(Error::invalid(&tree.file, &raw.element, problem));
        }
    }
    Ok(())
}
