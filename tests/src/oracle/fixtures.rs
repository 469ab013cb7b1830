//! Robots built directly in code, for the oracle's self-checks and for tests that need a `Robot` without files.
//!
//! Each builder documents the closed-form quantities its numbers are meant to reproduce.

use codegen::description::{Joint, JointKind, Link, ParamMode, Robot};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::path::PathBuf;

/// A differential-drive base: reference point at the base frame origin, axle midpoint at (-d, a_y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffDrive {
    /// Base mass, kg; its centre of mass is on the axle midpoint (height `com_height`).
    pub m_base: f64,
    /// Base inertia about the vertical axis through its centre of mass, kg m^2.
    pub i_base: f64,
    /// Height of the base centre of mass above the base frame, m (does not enter planar dynamics).
    pub com_height: f64,
    /// Distance of the reference point ahead of the axle, m (a_x = -d).
    pub d: f64,
    /// Lateral offset of the axle midpoint a_y, m.
    pub a_y: f64,
    /// Half the wheel separation l, m.
    pub l: f64,
    /// Wheel radius r, m.
    pub r: f64,
    /// Wheel mass, kg (centre of mass at the wheel centre).
    pub m_wheel: f64,
    /// Wheel inertia about its spin axis I_w, kg m^2.
    pub i_spin: f64,
    /// Wheel inertia about any diameter, kg m^2.
    pub i_transverse: f64,
    /// The left wheel's joint axis points along -y (s_L = -1) instead of +y.
    pub left_axis_negative: bool,
}

impl Default for DiffDrive {
    fn default() -> DiffDrive {
        DiffDrive {
            m_base: 10.0,
            i_base: 5.0,
            com_height: 0.1,
            d: 0.1,
            a_y: 0.0,
            l: 0.175,
            r: 0.05,
            m_wheel: 0.0,
            i_spin: 0.2,
            i_transverse: 0.1,
            left_axis_negative: false,
        }
    }
}

/// A link with mass `m`, centre of mass `com` and inertia `inertia` about it.
pub fn link(name: &str, m: f64, com: [f64; 3], inertia: Matrix3<f64>) -> Link {
    Link {
        name: name.to_owned(),
        mass: m,
        com: Vector3::from(com),
        inertia,
    }
}

/// A movable joint with a URDF-style origin (xyz, rpy with R = Rz(yaw) Ry(pitch) Rx(roll)) and axis.
pub fn joint(
    name: &str,
    kind: JointKind,
    parent: usize,
    child: usize,
    xyz: [f64; 3],
    rpy: [f64; 3],
    axis: [f64; 3],
) -> Joint {
    Joint {
        name: name.to_owned(),
        kind,
        parent,
        child,
        origin_rotation: Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner(),
        origin_translation: Vector3::from(xyz),
        axis: Vector3::from(axis).normalize(),
        limit: None,
    }
}

/// The base alone: links base_link (0), wheel_r (1), wheel_l (2); joints wheel_r_joint (0), wheel_l_joint (1).
pub fn diff_drive(p: &DiffDrive) -> Robot {
    let wheel_inertia =
        Matrix3::from_diagonal(&Vector3::new(p.i_transverse, p.i_spin, p.i_transverse));
    let left_axis = if p.left_axis_negative { -1.0 } else { 1.0 };
    Robot {
        name: "diffdrive".to_owned(),
        source: PathBuf::from("fixtures/diffdrive.yaml"),
        parameters: ParamMode::Numeric,
        gravity: 9.81,
        links: vec![
            link(
                "base_link",
                p.m_base,
                [-p.d, p.a_y, p.com_height],
                Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, p.i_base)),
            ),
            link("wheel_r", p.m_wheel, [0.0; 3], wheel_inertia),
            link("wheel_l", p.m_wheel, [0.0; 3], wheel_inertia),
        ],
        joints: vec![
            joint(
                "wheel_r_joint",
                JointKind::Continuous,
                0,
                1,
                [-p.d, p.a_y - p.l, p.r],
                [0.0; 3],
                [0.0, 1.0, 0.0],
            ),
            joint(
                "wheel_l_joint",
                JointKind::Continuous,
                0,
                2,
                [-p.d, p.a_y + p.l, p.r],
                [0.0; 3],
                [0.0, left_axis, 0.0],
            ),
        ],
        base_link: 0,
        right_wheel: 0,
        left_wheel: 1,
        wheel_radius: p.r,
        arm_joints: vec![],
        warnings: vec![],
    }
}

/// Spong's planar two-link arm (masses m_i, lengths l_i, centres of mass lc_i along the link, inertias I_i
/// about the axis through the centre of mass), mounted on a base at `mount` (base frame). Both joints turn
/// about -y of the base, so q_1 is measured from the base's +x axis towards +z (up) and gravity acts in the
/// arm's plane: Spong's G(q) holds with g = Robot::gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoLink {
    /// Link masses m_1, m_2, kg.
    pub m: [f64; 2],
    /// Link lengths l_1, l_2 (only l_1 enters), m.
    pub l: [f64; 2],
    /// Centre-of-mass distances lc_1, lc_2, m.
    pub lc: [f64; 2],
    /// Inertias about the joint-parallel axis through the centre of mass I_1, I_2, kg m^2.
    pub i: [f64; 2],
    /// Position of joint 1 in the base frame, m.
    pub mount: [f64; 3],
}

/// [`diff_drive`] plus Spong's two-link arm: links link1 (3), link2 (4); joints joint1 (2), joint2 (3).
pub fn two_link_on_base(base: &DiffDrive, arm: &TwoLink) -> Robot {
    let mut robot = diff_drive(base);
    robot.name = "two_link".to_owned();
    for k in 0..2 {
        // Off-diagonal ixz and distinct ixx, izz do not enter motion about y: they test that nothing leaks.
        let inertia = Matrix3::new(0.03, 0.0, 0.004, 0.0, arm.i[k], 0.0, 0.004, 0.0, 0.02);
        robot.links.push(link(
            &format!("link{}", k + 1),
            arm.m[k],
            [arm.lc[k], 0.0, 0.0],
            inertia,
        ));
    }
    let axis = [0.0, -1.0, 0.0];
    robot.joints.push(joint(
        "joint1",
        JointKind::Revolute,
        0,
        3,
        arm.mount,
        [0.0; 3],
        axis,
    ));
    robot.joints.push(joint(
        "joint2",
        JointKind::Revolute,
        3,
        4,
        [arm.l[0], 0.0, 0.0],
        [0.0; 3],
        axis,
    ));
    robot.arm_joints = vec![2, 3];
    robot
}

/// A spatial 4-joint arm (rpy-rotated origins, full inertia tensors, one prismatic joint, a fixed-offset
/// axis not aligned with the frame) on a base whose axle is behind and beside the reference point and whose
/// left wheel axis points along -y, with massive, axisymmetric wheels. No closed form: used for the
/// consistency checks (RNEA vs CRBA, energy, reduced vs full tree).
pub fn spatial_arm() -> Robot {
    let base = DiffDrive {
        d: 0.12,
        a_y: 0.04,
        m_wheel: 0.8,
        i_spin: 0.004,
        i_transverse: 0.0025,
        left_axis_negative: true,
        ..DiffDrive::default()
    };
    let mut robot = diff_drive(&base);
    robot.name = "spatial_arm".to_owned();
    // The base gets a full inertia tensor and an off-axle centre of mass, so nothing relies on symmetry.
    robot.links[0].com = Vector3::new(0.05, -0.02, 0.12);
    robot.links[0].inertia = Matrix3::new(0.8, 0.05, -0.03, 0.05, 1.1, 0.02, -0.03, 0.02, 1.4);
    let inertias = [
        Matrix3::new(
            0.020, 0.001, -0.002, 0.001, 0.018, 0.0015, -0.002, 0.0015, 0.012,
        ),
        Matrix3::new(
            0.015, -0.002, 0.001, -0.002, 0.030, 0.002, 0.001, 0.002, 0.025,
        ),
        Matrix3::new(
            0.008, 0.0005, 0.0, 0.0005, 0.006, -0.001, 0.0, -0.001, 0.009,
        ),
        Matrix3::new(
            0.004, 0.0, 0.0003, 0.0, 0.005, 0.0002, 0.0003, 0.0002, 0.003,
        ),
    ];
    let coms = [
        [0.01, 0.02, 0.1],
        [0.15, -0.01, 0.02],
        [0.0, 0.01, 0.08],
        [0.03, 0.0, -0.02],
    ];
    let masses = [2.0, 1.5, 0.9, 0.4];
    for k in 0..4 {
        robot.links.push(link(
            &format!("arm_link{}", k + 1),
            masses[k],
            coms[k],
            inertias[k],
        ));
    }
    robot.joints.extend([
        joint(
            "arm_joint1",
            JointKind::Revolute,
            0,
            3,
            [0.1, 0.02, 0.25],
            [0.0, 0.0, 0.3],
            [0.0, 0.0, 1.0],
        ),
        joint(
            "arm_joint2",
            JointKind::Revolute,
            3,
            4,
            [0.0, 0.03, 0.15],
            [std::f64::consts::FRAC_PI_2, 0.2, 0.0],
            [0.0, 0.0, 1.0],
        ),
        joint(
            "arm_joint3",
            JointKind::Prismatic,
            4,
            5,
            [0.3, 0.0, 0.0],
            [0.0, -0.4, 0.1],
            [1.0, 0.0, 0.0],
        ),
        joint(
            "arm_joint4",
            JointKind::Continuous,
            5,
            6,
            [0.05, 0.0, 0.02],
            [-0.3, 0.5, 0.7],
            [0.2, 0.6, 0.77],
        ),
    ]);
    robot.arm_joints = vec![2, 3, 4, 5];
    robot
}
