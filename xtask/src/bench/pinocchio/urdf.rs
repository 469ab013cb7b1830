//! A loaded description written back as a plain URDF, for Pinocchio to read the tree we derive from.
//!
//! Our loader lumps fixed joints, applies the YAML's overrides and locks, snaps rounded quarter turns and
//! repairs inertias (each listed in the description's warnings); writing the result keeps Pinocchio from
//! seeing a different robot than the generated code does. Every number is printed in Rust's shortest
//! round-trip form, and a joint's rotation as URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).

use codegen::description::{JointKind, Robot};
use nalgebra::Matrix3;
use std::fmt::Write as _;

/// The URDF text of `robot`: one `<link>` per body with its inertial, one `<joint>` per movable joint.
pub fn write(robot: &Robot) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<?xml version=\"1.0\"?>\n<robot name=\"{}\">",
        robot.name
    );
    for l in &robot.links {
        let _ = writeln!(s, "  <link name=\"{}\">", l.name);
        if l.mass > 0.0 {
            let i = &l.inertia;
            let _ = writeln!(
                s,
                "    <inertial>\n      <origin xyz=\"{:?} {:?} {:?}\" rpy=\"0 0 0\"/>\n      <mass value=\"{:?}\"/>\n      \
                 <inertia ixx=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyy=\"{:?}\" iyz=\"{:?}\" izz=\"{:?}\"/>\n    </inertial>",
                l.com.x,
                l.com.y,
                l.com.z,
                l.mass,
                i[(0, 0)],
                i[(0, 1)],
                i[(0, 2)],
                i[(1, 1)],
                i[(1, 2)],
                i[(2, 2)]
            );
        }
        s.push_str("  </link>\n");
    }
    for j in &robot.joints {
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        };
        let (r, p, y) = rpy(&j.origin_rotation);
        let t = &j.origin_translation;
        let _ = writeln!(
            s,
            "  <joint name=\"{}\" type=\"{kind}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    \
             <origin xyz=\"{:?} {:?} {:?}\" rpy=\"{r:?} {p:?} {y:?}\"/>\n    <axis xyz=\"{:?} {:?} {:?}\"/>",
            j.name,
            robot.links[j.parent].name,
            robot.links[j.child].name,
            t.x,
            t.y,
            t.z,
            j.axis.x,
            j.axis.y,
            j.axis.z
        );
        if j.kind != JointKind::Continuous {
            // Limits do not enter the dynamics; URDF requires them on revolute and prismatic joints.
            let finite = |v: f64, d: f64| if v.is_finite() { v } else { d };
            let (lo, hi, e, v) = j.limit.map_or((-1e9, 1e9, 1e9, 1e9), |l| {
                (
                    finite(l.lower, -1e9),
                    finite(l.upper, 1e9),
                    finite(l.effort, 1e9),
                    finite(l.velocity, 1e9),
                )
            });
            let _ = writeln!(
                s,
                "    <limit lower=\"{lo:?}\" upper=\"{hi:?}\" effort=\"{e:?}\" velocity=\"{v:?}\"/>"
            );
        }
        s.push_str("  </joint>\n");
    }
    s.push_str("</robot>\n");
    s
}

/// Roll, pitch, yaw of a rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll); at pitch = +-pi/2 the roll is 0.
fn rpy(m: &Matrix3<f64>) -> (f64, f64, f64) {
    let sp = (-m[(2, 0)]).clamp(-1.0, 1.0);
    let pitch = sp.asin();
    if (1.0 - sp.abs()) < 1e-12 {
        // Gimbal lock: only yaw - roll (or yaw + roll) is determined; take roll = 0.
        let yaw = (-m[(0, 1)]).atan2(m[(1, 1)]);
        (0.0, pitch, yaw)
    } else {
        (
            m[(2, 1)].atan2(m[(2, 2)]),
            pitch,
            m[(1, 0)].atan2(m[(0, 0)]),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::rpy;
    use nalgebra::Rotation3;

    #[test]
    fn rpy_reproduces_the_rotation() {
        for (r, p, y) in [
            (0.3, -0.4, 2.0),
            (0.0, std::f64::consts::FRAC_PI_2, 0.7),
            (-1.5, 0.2, -3.0),
        ] {
            let m = Rotation3::from_euler_angles(r, p, y).into_inner();
            let (a, b, c) = rpy(&m);
            let back = Rotation3::from_euler_angles(a, b, c).into_inner();
            assert!((back - m).abs().max() < 1e-12, "{r} {p} {y} -> {a} {b} {c}");
        }
    }
}
