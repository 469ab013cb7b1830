//! The bench robot family: a differential base carrying a spatial arm of n DoF, written as URDF + YAML.
//!
//! Every member shares one base (full inertia tensor, a lumped caster, wheels on a common axle) and
//! differs only in the arm length n, so the costs measured over the family isolate how they grow
//! with the arm. The arm is written the way commercial arm URDFs are (Franka, KUKA): joint origins
//! rotated by rpy = (+-pi/2, 0, small yaw), joint axes alternating between z and y of the joint
//! frame, and full inertia tensors with off-diagonal terms, so that no entry of M is trivially zero.

use anyhow::Context;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Smallest and largest arm DoF of the family.
pub const DOF_RANGE: std::ops::RangeInclusive<usize> = 2..=7;

/// Module name of the family member with an `n`-DoF arm.
pub fn name(n: usize) -> String {
    format!("family{n}")
}

/// Inertia tensor entries (ixx, ixy, ixz, iyy, iyz, izz) of arm link `k` (1-based), kg m^2.
///
/// The diagonal dominates the off-diagonal terms, so the tensor is positive definite, and the
/// diagonal entries satisfy the triangle inequality with margin, so the loader warns about nothing.
fn arm_inertia(k: usize) -> [f64; 6] {
    let s = 1.0 / (1.0 + 0.15 * k as f64);
    [
        0.021 * s,
        0.0011 * s,
        -0.0008 * s,
        0.019 * s,
        0.0006 * s,
        0.012 * s,
    ]
}

/// Writes one `<link>` with an `<inertial>` block (mass kg, centre of mass m, inertia kg m^2).
fn push_link(out: &mut String, name: &str, mass: f64, com: [f64; 3], i: [f64; 6], extra: &str) {
    let _ = write!(
        out,
        r#"  <link name="{name}">
    <inertial>
      <origin xyz="{} {} {}" rpy="0 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="{}" ixy="{}" ixz="{}" iyy="{}" iyz="{}" izz="{}"/>
    </inertial>
{extra}  </link>
"#,
        com[0], com[1], com[2], i[0], i[1], i[2], i[3], i[4], i[5]
    );
}

/// Writes one `<joint>`; `kind` is a URDF joint type, `limit` is appended verbatim when not empty.
#[allow(clippy::too_many_arguments)]
fn push_joint(
    out: &mut String,
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    xyz: [f64; 3],
    rpy: [f64; 3],
    axis: &str,
    limit: &str,
) {
    let _ = write!(
        out,
        r#"  <joint name="{name}" type="{kind}">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <origin xyz="{} {} {}" rpy="{} {} {}"/>
{axis}{limit}  </joint>
"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    );
}

/// Wheel radius of the family's base, m.
pub const WHEEL_RADIUS: f64 = 0.1;

/// The URDF of the family member with an `n`-DoF arm.
///
/// Base: 25 kg body with off-diagonal inertia, two 1.2 kg wheels (axisymmetric about their spin
/// axis y, axle 0.22 m either side of the base origin), a 0.3 kg caster lumped by a fixed joint.
/// Arm: a fixed mount 0.1 m ahead and 0.25 m above the base origin, then n revolute joints; joint k
/// sits 0.32 - 0.02 k m along the previous link's z axis, rotated by rpy = ((-1)^k pi/2, 0, 0.1 k),
/// with axis z for odd k and y for even k; link k has mass 3 - 0.3 k kg (never below 0.6 kg).
pub fn urdf(n: usize) -> String {
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0"?>"#);
    let _ = writeln!(
        out,
        r#"<!-- Bench family member: differential base + {n}-DoF spatial arm (cargo xtask bench). -->"#
    );
    let _ = writeln!(out, r#"<robot name="{}">"#, name(n));
    push_link(
        &mut out,
        "base_link",
        25.0,
        [0.02, -0.01, 0.12],
        [0.62, 0.012, -0.021, 0.81, 0.006, 1.12],
        "",
    );
    let wheel_geom = format!(
        "    <collision>\n      <origin xyz=\"0 0 0\" rpy=\"1.5707963267948966 0 0\"/>\n      <geometry><cylinder radius=\"{WHEEL_RADIUS}\" length=\"0.04\"/></geometry>\n    </collision>\n"
    );
    let wheel_i = [0.0032, 0.0, 0.0, 0.006, 0.0, 0.0032];
    push_link(&mut out, "wheel_r", 1.2, [0.0; 3], wheel_i, &wheel_geom);
    push_link(&mut out, "wheel_l", 1.2, [0.0; 3], wheel_i, &wheel_geom);
    push_link(
        &mut out,
        "caster",
        0.3,
        [0.0; 3],
        [2e-4, 0.0, 0.0, 2e-4, 0.0, 2e-4],
        "",
    );
    let axis_y = "    <axis xyz=\"0 1 0\"/>\n";
    let axis_z = "    <axis xyz=\"0 0 1\"/>\n";
    push_joint(
        &mut out,
        "wheel_r_joint",
        "continuous",
        "base_link",
        "wheel_r",
        [0.0, -0.22, 0.0],
        [0.0; 3],
        axis_y,
        "",
    );
    push_joint(
        &mut out,
        "wheel_l_joint",
        "continuous",
        "base_link",
        "wheel_l",
        [0.0, 0.22, 0.0],
        [0.0; 3],
        axis_y,
        "",
    );
    push_joint(
        &mut out,
        "caster_joint",
        "fixed",
        "base_link",
        "caster",
        [-0.35, 0.0, -0.07],
        [0.0; 3],
        "",
        "",
    );
    push_link(
        &mut out,
        "arm_link0",
        2.0,
        [0.0, 0.0, 0.05],
        [0.006, 0.0002, 0.0001, 0.006, -0.0001, 0.004],
        "",
    );
    push_joint(
        &mut out,
        "arm_mount",
        "fixed",
        "base_link",
        "arm_link0",
        [0.1, 0.0, 0.25],
        [0.0; 3],
        "",
        "",
    );
    for k in 1..=n {
        let len = 0.32 - 0.02 * k as f64;
        let mass = (3.0 - 0.3 * k as f64).max(0.6);
        let child = format!("arm_link{k}");
        push_link(
            &mut out,
            &child,
            mass,
            [0.01, -0.004 * k as f64, 0.4 * len],
            arm_inertia(k),
            "",
        );
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        let rpy = [sign * std::f64::consts::FRAC_PI_2, 0.0, 0.1 * k as f64];
        let axis = if k % 2 == 1 { axis_z } else { axis_y };
        let limit = "    <limit lower=\"-2.8\" upper=\"2.8\" effort=\"80\" velocity=\"2.2\"/>\n";
        let parent = format!("arm_link{}", k - 1);
        push_joint(
            &mut out,
            &format!("arm_joint{k}"),
            "revolute",
            &parent,
            &child,
            [0.0, 0.0, len],
            rpy,
            axis,
            limit,
        );
    }
    out.push_str("</robot>\n");
    out
}

/// The YAML of the family member with an `n`-DoF arm (numeric parameters, default joint order).
pub fn yaml(n: usize) -> String {
    format!(
        "# Bench family member (cargo xtask bench): differential base + {n}-DoF spatial arm.\n\
         name: {}\nurdf: robot.urdf\nbase:\n  link: base_link\n  drive: differential\n  \
         right_wheel: wheel_r_joint\n  left_wheel: wheel_l_joint\n  wheel_radius: {WHEEL_RADIUS}\n\
         parameters: numeric\ngravity: 9.81\n",
        name(n)
    )
}

/// Writes `<dir>/<name>/robot.urdf` and `robot.yaml` for the `n`-DoF member; returns the YAML path.
pub fn write(dir: &Path, n: usize) -> anyhow::Result<PathBuf> {
    let robot_dir = dir.join(name(n));
    std::fs::create_dir_all(&robot_dir)
        .with_context(|| format!("{}: cannot create directory", robot_dir.display()))?;
    let urdf_path = robot_dir.join("robot.urdf");
    std::fs::write(&urdf_path, urdf(n))
        .with_context(|| format!("{}: cannot write", urdf_path.display()))?;
    let yaml_path = robot_dir.join("robot.yaml");
    std::fs::write(&yaml_path, yaml(n))
        .with_context(|| format!("{}: cannot write", yaml_path.display()))?;
    Ok(yaml_path)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every family member loads through the real description loader with the expected
    /// coordinates, no warnings, and arm links whose inertia keeps its off-diagonal terms.
    #[test]
    fn family_members_load_with_expected_shape() {
        let dir = tempfile::Builder::new()
            .prefix("wmm-bench-family-")
            .tempdir()
            .unwrap();
        for n in DOF_RANGE {
            let yaml = write(dir.path(), n).unwrap();
            let robot = codegen::description::load(&yaml).unwrap();
            assert_eq!(robot.name, name(n));
            assert_eq!(robot.arm_joints.len(), n, "family{n}: arm coordinates");
            assert_eq!(
                robot.joints.len(),
                n + 2,
                "family{n}: wheels plus arm joints"
            );
            assert!(robot.warnings.is_empty(), "family{n}: {:?}", robot.warnings);
            assert!((robot.wheel_radius - WHEEL_RADIUS).abs() < 1e-15);
            let last = &robot.links[robot.joints[robot.arm_joints[n - 1]].child];
            assert!(
                last.inertia[(0, 1)].abs() > 1e-5,
                "family{n}: off-diagonal inertia kept"
            );
        }
        dir.close().unwrap();
    }

    /// The generator is deterministic and each member differs from the next only by its arm.
    #[test]
    fn urdf_is_deterministic_and_grows_with_n() {
        assert_eq!(urdf(4), urdf(4));
        assert!(urdf(5).len() > urdf(4).len());
        assert_eq!(urdf(3).matches("type=\"revolute\"").count(), 3);
        assert_eq!(urdf(7).matches("type=\"revolute\"").count(), 7);
    }
}
