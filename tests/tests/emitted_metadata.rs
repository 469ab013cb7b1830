//! The metadata every generated module carries (arm and wheel joints with kinds and limits,
//! parameters by name) checked against the robots' URDFs read directly with urdf-rs, not through the generator.

use model::{ArmJoint, Dynamics, JointKind};
use std::path::PathBuf;

/// `model/robots/<name>/`.
fn robot_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../model/robots")
        .join(name)
}

/// The value of `key:` in `model/robots/<name>/robot.yaml` (top-level or nested, quotes removed).
fn yaml_entry(name: &str, key: &str) -> String {
    let path = robot_dir(name).join("robot.yaml");
    let yaml = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}/robot.yaml: {e}"));
    yaml.lines()
        .find_map(|l| l.trim().strip_prefix(key)?.strip_prefix(':'))
        .map(|v| v.trim().trim_matches(['"', '\'']).to_string())
        .unwrap_or_else(|| panic!("{name}/robot.yaml has no {key} entry"))
}

/// The URDF of a checked-in robot: the `urdf:` entry of `model/robots/<name>/robot.yaml`, relative
/// to that directory (`robot.urdf`, or another robot's, as `arm7_sym` reuses `../arm7/robot.urdf`).
fn urdf_of(name: &str) -> urdf_rs::Robot {
    let path = robot_dir(name).join(yaml_entry(name, "urdf"));
    urdf_rs::read_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// What the URDF says about one joint, in the generated metadata's terms: the kind, and the
/// limits with an empty position range or a non-positive effort or velocity meaning "none".
fn expected(urdf: &urdf_rs::Robot, name: &str) -> (JointKind, [f64; 4]) {
    let j = urdf
        .joints
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("joint {name} not in the URDF"));
    let kind = match j.joint_type {
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        ref other => panic!("joint {name} is {other:?}"),
    };
    let l = &j.limit;
    let inf = f64::INFINITY;
    let bounded = kind != JointKind::Continuous && l.lower < l.upper;
    let (lo, hi) = if bounded {
        (l.lower, l.upper)
    } else {
        (-inf, inf)
    };
    let pos = |x: f64| if x > 0.0 { x } else { inf };
    (kind, [lo, hi, pos(l.effort), pos(l.velocity)])
}

fn check_joints(robot: &str, coordinates: &[&str], joints: &[ArmJoint]) {
    let urdf = urdf_of(robot);
    assert_eq!(joints.len() + 3, coordinates.len(), "{robot}: NA");
    for (j, coord) in joints.iter().zip(&coordinates[3..]) {
        assert_eq!(j.name, *coord, "{robot}: arm joint order");
        let (kind, [lo, hi, effort, velocity]) = expected(&urdf, j.name);
        assert_eq!(j.kind, kind, "{robot}/{}: kind", j.name);
        assert_eq!(
            [j.lower, j.upper, j.effort, j.velocity],
            [lo, hi, effort, velocity],
            "{robot}/{}: limits",
            j.name
        );
        assert_eq!(j.is_bounded(), lo.is_finite(), "{robot}/{}", j.name);
    }
}

#[test]
fn arm_joints_match_each_urdf() {
    for robot in model::ROBOTS {
        model::dispatch!(robot, m => {
            assert_eq!(m::ARM_JOINTS.len(), m::NA);
            assert_eq!(
                <m::Model<f64> as Dynamics<f64, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>>::ARM_JOINTS,
                &m::ARM_JOINTS[..]
            );
            check_joints(robot, &m::COORDINATES, &m::ARM_JOINTS);
        }, _ => unreachable!("{robot} listed in ROBOTS but not dispatched"));
    }
}

/// Each robot's `WHEEL_JOINTS` are its YAML's right and left wheel joints, with the URDF's kind,
/// effort and velocity limits (infinite where it gives none) and no position bounds.
#[test]
fn wheel_joints_match_each_urdf() {
    let mut rated = 0;
    for robot in model::ROBOTS {
        model::dispatch!(robot, m => {
            assert_eq!(
                <m::Model<f64> as Dynamics<f64, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>>::WHEEL_JOINTS,
                m::WHEEL_JOINTS
            );
            let urdf = urdf_of(robot);
            for (j, key) in m::WHEEL_JOINTS.iter().zip(["right_wheel", "left_wheel"]) {
                assert_eq!(j.name, yaml_entry(robot, key), "{robot}: {key}");
                let (kind, [_, _, effort, velocity]) = expected(&urdf, j.name);
                assert_eq!(j.kind, kind, "{robot}/{}: kind", j.name);
                assert_eq!(
                    [j.lower, j.upper, j.effort, j.velocity],
                    [f64::NEG_INFINITY, f64::INFINITY, effort, velocity],
                    "{robot}/{}: limits",
                    j.name
                );
                rated += usize::from(effort.is_finite());
            }
        }, _ => unreachable!("{robot} listed in ROBOTS but not dispatched"));
    }
    // arm7 and arm7_sym rate both wheels: the finite limits are exercised too.
    assert!(rated >= 4, "{rated} rated wheels");
}

/// Setting each parameter by name changes exactly the field of that name (read back through the
/// derived `Debug`, which the accessors do not use) and nothing else.
#[test]
fn parameters_by_name_address_their_own_field() {
    let mut symbolic = 0;
    for robot in model::ROBOTS {
        model::dispatch!(robot, m => {
            let names = m::Params::<f64>::NAMES;
            assert_eq!(names.len(), m::NP);
            assert_eq!(
                <m::Model<f64> as Dynamics<f64, { m::NQ }, { m::NV }, { m::NU }, { m::NC }>>::PARAM_NAMES,
                &names[..]
            );
            let base = m::Params::default();
            for (i, name) in names.iter().enumerate() {
                let mut p = base;
                let marker = 1.0e6 + i as f64 + 0.25;
                *p.get_mut(name).unwrap_or_else(|| panic!("{robot}: no field {name}")) = marker;
                assert_eq!(p.get(name), Some(marker), "{robot}/{name}");
                let shown = format!("{p:?}");
                assert!(shown.contains(&format!("{name}: {marker:?}")), "{robot}/{name}: {shown}");
                for other in names.iter().filter(|o| *o != name) {
                    assert_eq!(p.get(other), base.get(other), "{robot}: {name} changed {other}");
                }
            }
            let mut p = base;
            assert!(p.get("no_such_parameter").is_none());
            assert!(p.get_mut("no_such_parameter").is_none());
            symbolic += usize::from(!names.is_empty());
        }, _ => unreachable!("{robot} listed in ROBOTS but not dispatched"));
    }
    assert!(
        symbolic >= 2,
        "the paper and offset_base robots are symbolic"
    );
}
