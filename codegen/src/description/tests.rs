//! Unit tests of lumping (against hand-computed parallel-axis results and point-mass clouds)
//! and of loading the checked-in robots.

use super::lump::{Body, Pose, combine, lump};
use super::raw::{RawJoint, RawKind, RawLink, RawTree};
use super::{JointKind, Robot, load};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

fn assert_mat(a: &Matrix3<f64>, b: &Matrix3<f64>) {
    for (x, y) in a.iter().zip(b.iter()) {
        assert!(close(*x, *y), "\n{a}\n!=\n{b}");
    }
}

fn raw_link(name: &str, mass: f64, com: [f64; 3], inertia: [f64; 6]) -> RawLink {
    RawLink {
        name: name.into(),
        element: format!("link '{name}'"),
        mass,
        com_xyz: com,
        com_rpy: [0.0; 3],
        inertia,
        collision_radius: None,
    }
}

fn raw_joint(
    name: &str,
    kind: RawKind,
    parent: &str,
    child: &str,
    xyz: [f64; 3],
    rpy: [f64; 3],
) -> RawJoint {
    RawJoint {
        name: name.into(),
        element: format!("joint '{name}'"),
        kind,
        parent: parent.into(),
        child: child.into(),
        xyz,
        rpy,
        axis: [0.0, 0.0, 1.0],
        limit: None,
        mimic: None,
        locked: None,
    }
}

/// Parent A (2 kg at (0.1, 0, 0), diag(1, 2, 3)) and child B (1 kg at (0.2, 0, 0) in its frame,
/// diag(0.1, 0.2, 0.3)) fixed at (0, 0.5, 0) with yaw 90 degrees. By hand: B's centre is at
/// (0, 0.7, 0) in A with inertia diag(0.2, 0.1, 0.3); the total is 3 kg at (0.2/3, 0.7/3, 0);
/// the offsets d_A = (0.1/3, -0.7/3, 0), d_B = (-0.2/3, 1.4/3, 0) add
/// m (|d|^2 1 - d d^T): Ixx += 2.94/9, Iyy += 0.06/9, Izz += 3/9, Ixy += 0.42/9.
#[test]
fn lumping_matches_hand_computed_parallel_axis() {
    let tree = RawTree {
        file: "hand.urdf".into(),
        links: vec![
            raw_link("a", 2.0, [0.1, 0.0, 0.0], [1.0, 0.0, 0.0, 2.0, 0.0, 3.0]),
            raw_link("b", 1.0, [0.2, 0.0, 0.0], [0.1, 0.0, 0.0, 0.2, 0.0, 0.3]),
            raw_link("c", 1.0, [0.0; 3], [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]),
        ],
        joints: vec![
            raw_joint(
                "ab",
                RawKind::Fixed,
                "a",
                "b",
                [0.0, 0.5, 0.0],
                [0.0, 0.0, std::f64::consts::FRAC_PI_2],
            ),
            raw_joint("bc", RawKind::Revolute, "b", "c", [0.3, 0.0, 0.0], [0.0; 3]),
        ],
    };
    let l = lump(&tree, 0).unwrap();
    assert_eq!(l.links.len(), 2);
    let a = &l.links[0];
    assert!(close(a.mass, 3.0));
    assert!(close(a.com.x, 0.2 / 3.0) && close(a.com.y, 0.7 / 3.0) && close(a.com.z, 0.0));
    let expected = Matrix3::new(
        1.2 + 2.94 / 9.0,
        0.42 / 9.0,
        0.0,
        0.42 / 9.0,
        2.1 + 0.06 / 9.0,
        0.0,
        0.0,
        0.0,
        3.3 + 3.0 / 9.0,
    );
    assert_mat(&a.inertia, &expected);
    // The movable joint below B now hangs off A: origin (0, 0.5, 0) + Rz(90) (0.3, 0, 0) = (0, 0.8, 0).
    let j = &l.joints[0];
    assert_eq!((j.parent, j.child), (0, 1));
    assert!(close(j.origin_translation.x, 0.0) && close(j.origin_translation.y, 0.8));
    assert!(close(j.origin_rotation[(1, 0)], 1.0) && close(j.origin_rotation[(0, 1)], -1.0));
}

/// base_footprint (1 kg at its origin) is the fixed parent of base_link, 0.1 m up and 0.05 m
/// ahead; the wheel hangs off base_footprint. Re-rooting at base_link puts the footprint's mass
/// at (-0.05, 0, -0.1) and the wheel joint at its footprint position minus (0.05, 0, 0.1).
#[test]
fn reroots_fixed_ancestors_into_the_base() {
    let tree = RawTree {
        file: "reroot.urdf".into(),
        links: vec![
            raw_link(
                "base_footprint",
                1.0,
                [0.0; 3],
                [0.01, 0.0, 0.0, 0.01, 0.0, 0.01],
            ),
            raw_link("base_link", 3.0, [0.0; 3], [0.1, 0.0, 0.0, 0.1, 0.0, 0.1]),
            raw_link("wheel", 0.5, [0.0; 3], [0.01, 0.0, 0.0, 0.02, 0.0, 0.01]),
        ],
        joints: vec![
            raw_joint(
                "fp",
                RawKind::Fixed,
                "base_footprint",
                "base_link",
                [0.05, 0.0, 0.1],
                [0.0; 3],
            ),
            raw_joint(
                "w",
                RawKind::Continuous,
                "base_footprint",
                "wheel",
                [-0.1, 0.2, 0.08],
                [0.0; 3],
            ),
        ],
    };
    let l = lump(&tree, 1).unwrap();
    assert_eq!(l.links[0].name, "base_link");
    assert!(close(l.links[0].mass, 4.0));
    // Centre: (3 * 0 + 1 * (-0.05, 0, -0.1)) / 4.
    assert!(close(l.links[0].com.x, -0.0125) && close(l.links[0].com.z, -0.025));
    let t = l.joints[0].origin_translation;
    assert!(
        close(t.x, -0.15) && close(t.y, 0.2) && close(t.z, -0.02),
        "{t}"
    );
    assert_eq!(l.joints[0].parent, 0);
}

/// Six point masses m/6 at +-s_k e_k (principal frame) reproduce mass m, centre 0 and
/// diag(I1, I2, I3) when s_x^2 = 3 (I2 + I3 - I1) / (2 m) and cyclically.
fn point_cloud(b: &Body, principal: &Matrix3<f64>, moments: [f64; 3]) -> Vec<(f64, Vector3<f64>)> {
    let [i1, i2, i3] = moments;
    let s = [
        (1.5 * (i2 + i3 - i1) / b.mass).sqrt(),
        (1.5 * (i3 + i1 - i2) / b.mass).sqrt(),
        (1.5 * (i1 + i2 - i3) / b.mass).sqrt(),
    ];
    let mut pts = Vec::new();
    for (k, sk) in s.iter().enumerate() {
        for sign in [-1.0, 1.0] {
            let p = principal.column(k) * (sign * sk) + b.com;
            pts.push((b.mass / 6.0, p));
        }
    }
    pts
}

fn cloud_inertia(pts: &[(f64, Vector3<f64>)]) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m: f64 = pts.iter().map(|p| p.0).sum();
    let c = pts.iter().fold(Vector3::zeros(), |a, p| a + p.1 * p.0) / m;
    let i = pts.iter().fold(Matrix3::zeros(), |a, (mi, p)| {
        let d = p - c;
        a + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * *mi
    });
    (m, c, i)
}

prop_compose! {
    fn body_and_pose()(
        m in 0.1..5.0_f64, c in prop::array::uniform3(-1.0..1.0_f64),
        moments in prop::array::uniform3(0.5..1.0_f64), axes in prop::array::uniform3(-3.0..3.0_f64),
        xyz in prop::array::uniform3(-1.0..1.0_f64), rpy in prop::array::uniform3(-3.0..3.0_f64),
    ) -> (Body, Matrix3<f64>, [f64; 3], Pose) {
        // Moments in [0.5, 1] always satisfy the triangle inequality, as a point cloud needs.
        let principal = Pose::from_xyz_rpy([0.0; 3], axes).rot;
        let inertia = principal * Matrix3::from_diagonal(&Vector3::from(moments)) * principal.transpose();
        (Body { mass: m, com: Vector3::from(c), inertia }, principal, moments, Pose::from_xyz_rpy(xyz, rpy))
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    /// Transforming and combining two bodies equals the inertia of their moved point clouds.
    #[test]
    fn combine_agrees_with_point_clouds(a in body_and_pose(), b in body_and_pose()) {
        let (ba, pa, ma, _) = a;
        let (bb, pb, mb, t) = b;
        let lumped = combine(&[ba, bb.transformed(&t)]);
        let mut pts = point_cloud(&ba, &pa, ma);
        pts.extend(point_cloud(&bb, &pb, mb).into_iter().map(|(m, p)| (m, t.rot * p + t.trans)));
        let (m, c, i) = cloud_inertia(&pts);
        prop_assert!((lumped.mass - m).abs() < 1e-12);
        // Point clouds sit up to ~2 m out, so rounding of order 1e-15 m scales up in the sums.
        prop_assert!((lumped.com - c).norm() < 1e-10, "{} vs {}", lumped.com, c);
        prop_assert!((lumped.inertia - i).norm() < 1e-10, "{} vs {}", lumped.inertia, i);
    }
}

fn load_ok(rel: &str) -> Robot {
    let path = repo().join(rel);
    load(&path).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

fn joint_names(r: &Robot, idx: &[usize]) -> Vec<String> {
    idx.iter().map(|&i| r.joints[i].name.clone()).collect()
}

#[test]
fn paper_robot_loads_with_the_papers_values() {
    let r = load_ok("model/robots/paper/robot.yaml");
    assert_eq!(r.name, "paper");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert_eq!(joint_names(&r, &r.arm_joints), ["joint1", "joint2"]);
    assert_eq!(r.links[r.base_link].mass, 10.0);
    assert_eq!(r.links[r.base_link].inertia[(2, 2)], 5.0);
    assert_eq!(r.wheel_radius, 0.05);
    let (wr, wl) = (&r.joints[r.right_wheel], &r.joints[r.left_wheel]);
    // 2l = 0.35 m and d = 0.001 m: the axle midpoint is at (-0.001, 0).
    assert!(close(
        wl.origin_translation.y - wr.origin_translation.y,
        0.35
    ));
    assert!(close(wr.origin_translation.x, -0.001) && close(wl.origin_translation.x, -0.001));
    assert_eq!(r.links[wr.child].inertia[(1, 1)], 1.0);
    assert_eq!(r.joints[r.arm_joints[0]].axis, Vector3::z());
    assert_eq!(r.joints[r.arm_joints[1]].axis, Vector3::y());
}

#[test]
fn arm7_lumps_fixed_links_and_reroots_at_base_link() {
    let r = load_ok("model/robots/arm7/robot.yaml");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    assert_eq!(r.links.len(), 10);
    assert_eq!(r.links[0].name, "base_link");
    let names: Vec<String> = (1..=7).map(|k| format!("joint{k}")).collect();
    assert_eq!(joint_names(&r, &r.arm_joints), names);
    // base_link + caster + arm_mount (base_footprint is massless); link7 + flange + hand.
    assert!(close(r.links[0].mass, 25.0 + 0.4 + 2.9));
    let link7 = r.links.iter().find(|l| l.name == "link7").unwrap();
    assert!(close(link7.mass, 0.7 + 0.2 + 0.73));
    assert_eq!(r.wheel_radius, 0.09);
    for w in [r.right_wheel, r.left_wheel] {
        let a = r.joints[w].origin_rotation * r.joints[w].axis;
        assert!((a - Vector3::y()).norm() < 1e-12, "{a}");
    }
    assert!(
        r.links
            .iter()
            .any(|l| l.inertia[(0, 1)] != 0.0 && l.inertia[(1, 2)] != 0.0)
    );
    assert_eq!(r.parameters, super::ParamMode::Numeric);
}

#[test]
fn offset_base_has_its_axle_behind_and_beside() {
    let r = load_ok("model/robots/offset_base/robot.yaml");
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    let (wr, wl) = (&r.joints[r.right_wheel], &r.joints[r.left_wheel]);
    let mid = (wr.origin_translation + wl.origin_translation) / 2.0;
    assert!(close(mid.x, -0.2) && close(mid.y, 0.05));
    assert_eq!(wl.axis, -Vector3::y());
    assert_eq!(wr.axis, Vector3::y());
    assert_eq!(r.joints[r.arm_joints[0]].kind, JointKind::Prismatic);
}

#[test]
fn test_robots_load() {
    for rel in ["diffdrive", "diffdrive_nowheel", "planar2"] {
        let r = load_ok(&format!("tests/robots/{rel}/robot.yaml"));
        assert!(r.warnings.is_empty(), "{rel}: {:?}", r.warnings);
        assert_eq!(r.name, rel);
    }
}

#[test]
fn both_routes_give_the_same_robot() {
    let via_urdf = load_ok("tests/robots/planar2/robot.yaml");
    let mut inline = load_ok("tests/robots/planar2/inline.yaml");
    assert_ne!(via_urdf.source, inline.source);
    inline.source = via_urdf.source.clone();
    assert_eq!(via_urdf, inline);
}

/// Writes `text` as `robot.yaml` into a fresh directory, returning the directory's guard (the
/// directory is removed when it drops) and the file's path.
fn write_temp(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::Builder::new()
        .prefix(&format!("codegen-desc-{name}-"))
        .tempdir()
        .unwrap();
    let path = dir.path().join("robot.yaml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

const WARN_BASE: &str = "name: warn\nbase: {link: b, drive: differential, right_wheel: jr, left_wheel: jl, wheel_radius: 0.1}\n";

#[test]
fn significant_triangle_inequality_violation_is_an_error_with_the_fix() {
    let yaml = format!(
        "{WARN_BASE}links:\n  - {{name: b, mass: 1, inertia: {{ixx: 0.1, iyy: 0.2, izz: 0.5}}}}\n  - {{name: r, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1}}}}\n  - {{name: l, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1}}}}\njoints:\n  - {{name: jr, type: continuous, parent: b, child: r, origin: {{xyz: [0, -0.2, 0]}}, axis: [0, 1, 0]}}\n  - {{name: jl, type: continuous, parent: b, child: l, origin: {{xyz: [0, 0.2, 0]}}, axis: [0, 1, 0]}}\n"
    );
    let (_dir, path) = write_temp("triangle", &yaml);
    let e = load(&path).unwrap_err().to_string();
    // The moments, the violated inequality and the nearest consistent inertia (the
    // violation 0.2 moves each moment by 0.2 / 3: 0.1667, 0.2667, 0.4333).
    assert!(
        e.contains("links[0] 'b'")
            && e.contains("violate the triangle inequality")
            && e.contains("1.000000e-1")
            && e.contains("5.000000e-1")
            && e.contains("ixx 1.666667e-1")
            && e.contains("izz 4.333333e-1"),
        "{e}"
    );
}

#[test]
fn lopsided_wheel_is_an_error_with_offset_and_asymmetry() {
    let yaml = format!(
        "{WARN_BASE}links:\n  - {{name: b, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1}}}}\n  - {{name: r, mass: 1, com: {{xyz: [0.01, 0, 0]}}, inertia: {{ixx: 1, iyy: 1, izz: 1.5}}}}\n  - {{name: l, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1}}}}\njoints:\n  - {{name: jr, type: continuous, parent: b, child: r, origin: {{xyz: [0, -0.2, 0]}}, axis: [0, 1, 0]}}\n  - {{name: jl, type: continuous, parent: b, child: l, origin: {{xyz: [0, 0.2, 0]}}, axis: [0, 1, 0]}}\n"
    );
    let (_dir, path) = write_temp("lopsided", &yaml);
    let e = load(&path).unwrap_err().to_string();
    assert!(
        e.contains("wheel link 'r'") && e.contains("1.000e-2 m") && e.contains("5.000e-1 kg m^2"),
        "{e}"
    );
}

/// URDF's rpy is fixed-axis roll about x, then pitch about y, then yaw about z: R = Rz Ry Rx,
/// written out here from the elementary rotations.
#[test]
fn rpy_is_rz_ry_rx() {
    let (r, p, y) = (0.3_f64, -0.7_f64, 1.9_f64);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
    let ry = Matrix3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
    let rz = Matrix3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
    assert_mat(&super::raw::rpy_matrix([r, p, y]), &(rz * ry * rx));
}

/// A URDF link without `<inertial>` is massless, a joint without `<axis>` turns about x, the
/// inertial frame's rpy rotates the inertia into the link frame, and extras are ignored.
#[test]
fn urdf_defaults_and_extras() {
    let urdf = r#"<robot name="d">
  <link name="b"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="wr"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="wl"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="ghost"/>
  <link name="arm"><inertial><origin rpy="0 0 1.5707963267948966"/><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial>
    <visual><geometry><mesh filename="package://x/arm.stl"/></geometry><material name="m"><color rgba="1 0 0 1"/></material></visual></link>
  <joint name="jr" type="continuous"><parent link="b"/><child link="wr"/><origin xyz="0 -0.2 0"/><axis xyz="0 1 0"/></joint>
  <joint name="jl" type="continuous"><parent link="b"/><child link="wl"/><origin xyz="0 0.2 0"/><axis xyz="0 1 0"/></joint>
  <joint name="g" type="fixed"><parent link="b"/><child link="ghost"/></joint>
  <joint name="a" type="revolute"><parent link="ghost"/><child link="arm"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <transmission name="t"><type>x</type><joint name="a"/></transmission>
  <gazebo reference="arm"><mu1>0.5</mu1></gazebo>
</robot>"#;
    let yaml = "name: d\nurdf: robot.urdf\nbase: {link: b, drive: differential, right_wheel: jr, left_wheel: jl, wheel_radius: 0.1}\n";
    let (_dir, path) = write_temp("defaults", yaml);
    std::fs::write(path.with_file_name("robot.urdf"), urdf).unwrap();
    let r = load(&path).unwrap();
    let a = &r.joints[r.arm_joints[0]];
    assert_eq!(a.axis, Vector3::x());
    assert_eq!(r.links[r.base_link].mass, 2.0);
    let arm = &r.links[a.child];
    // Rz(90) diag(0.1, 0.2, 0.25) Rz(90)^T = diag(0.2, 0.1, 0.25).
    assert_mat(
        &arm.inertia,
        &Matrix3::from_diagonal(&Vector3::new(0.2, 0.1, 0.25)),
    );
    assert_eq!(r.links.len(), 4, "ghost is lumped into the base");
}

/// A wheel turned by a rounded rpy ("1.5708" for pi/2) is snapped onto the base's y axis with a
/// warning that prints the deviation, instead of being rejected.
#[test]
fn rounded_wheel_rpy_is_snapped_with_a_warning() {
    let yaml = format!(
        "{WARN_BASE}links:\n  - {{name: b, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1}}}}\n  - {{name: r, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1.5}}}}\n  - {{name: l, mass: 1, inertia: {{ixx: 1, iyy: 1.5, izz: 1}}}}\njoints:\n  - {{name: jr, type: continuous, parent: b, child: r, origin: {{xyz: [0, -0.2, 0], rpy: [-1.5708, 0, 0]}}, axis: [0, 0, 1]}}\n  - {{name: jl, type: continuous, parent: b, child: l, origin: {{xyz: [0, 0.2, 0]}}, axis: [0, 1, 0]}}\n"
    );
    let (_dir, path) = write_temp("snap", &yaml);
    let r = load(&path).unwrap();
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    // cos(1.5708) = -3.67e-6: the deviation from +y.
    assert!(
        r.warnings[0].contains("3.67320510") && r.warnings[0].contains("snapped"),
        "{}",
        r.warnings[0]
    );
    let j = &r.joints[r.right_wheel];
    let a = j.origin_rotation * j.axis;
    assert!((a - Vector3::y()).norm() < 1e-15, "{a}");
}

/// Every checked-in description (model/robots/*, tests/robots/*) loads, with deterministic output.
#[test]
fn every_checked_in_robot_loads() {
    let mut count = 0;
    for dir in ["model/robots", "tests/robots"] {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(repo().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path().join("robot.yaml"))
            .filter(|p| p.is_file())
            .collect();
        entries.sort();
        for yaml in entries {
            let a = load(&yaml).unwrap_or_else(|e| panic!("{e}"));
            let b = load(&yaml).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(a, b, "{}", yaml.display());
            count += 1;
        }
    }
    assert!(count >= 6, "only {count} robots found");
}

/// The projection of the issue's sensor inertia (eigenvalues -3.5e-8, 3.5e-8, 9.1e-8): clip to
/// (0, 3.5e-8, 9.1e-8), then the triangle violation v = 5.6e-8 moves each moment by v / 3.
#[test]
fn consistent_moments_clip_then_meet_the_triangle_inequality() {
    let c = super::repair::consistent_moments([-3.5e-8, 3.5e-8, 9.1e-8]);
    let v = 9.1e-8 - 3.5e-8;
    let want = [v / 3.0, 3.5e-8 + v / 3.0, 9.1e-8 - v / 3.0];
    for k in 0..3 {
        assert!((c[k] - want[k]).abs() < 1e-22, "{c:?} != {want:?}");
    }
    assert!(c[0] + c[1] >= c[2] * (1.0 - 1e-12), "{c:?}");
    // Consistent moments are left alone.
    assert_eq!(
        super::repair::consistent_moments([1.0, 2.0, 2.5]),
        [1.0, 2.0, 2.5]
    );
}

proptest! {
    /// Whatever the moments, the projection is non-negative and satisfies every triangle inequality.
    #[test]
    fn consistent_moments_are_physical(a in -1.0..1.0_f64, b in -1.0..1.0_f64, c in -1.0..3.0_f64) {
        let mut m = [a, b, c];
        m.sort_by(f64::total_cmp);
        let p = super::repair::consistent_moments(m);
        prop_assert!(p.iter().all(|&x| x >= 0.0), "{p:?}");
        for k in 0..3 {
            let others: f64 = (0..3).filter(|&j| j != k).map(|j| p[j]).sum();
            prop_assert!(others >= p[k] - 1e-12, "{p:?}");
        }
    }
}

const LOCK_BASE: &str = "name: lock\nbase: {link: b, drive: differential, right_wheel: jr, left_wheel: jl, wheel_radius: 0.1}\n";

/// Locking a revolute joint about z at p puts a child centre of mass at (d, 0, 0) of the child
/// frame at o + (d cos p, d sin p, 0) in the parent: the lumped base's centre of mass is the
/// mass-weighted mean (base 1 kg at the origin, child 1 kg), so (o + R(p) d) / 2.
#[test]
fn a_locked_joint_is_fixed_at_its_position() {
    let p = 0.7_f64;
    let yaml = format!(
        "{LOCK_BASE}links:\n  - {{name: b, mass: 1, inertia: {{ixx: 1, iyy: 1, izz: 1}}}}\n  - {{name: r, mass: 1, inertia: {{ixx: 1, iyy: 2, izz: 1}}}}\n  - {{name: l, mass: 1, inertia: {{ixx: 1, iyy: 2, izz: 1}}}}\n  - {{name: head, mass: 1, com: {{xyz: [0.2, 0, 0]}}, inertia: {{ixx: 0.1, iyy: 0.1, izz: 0.1}}}}\n  - {{name: arm, mass: 1, inertia: {{ixx: 0.1, iyy: 0.1, izz: 0.1}}}}\njoints:\n  - {{name: jr, type: continuous, parent: b, child: r, origin: {{xyz: [0, -0.2, 0]}}, axis: [0, 1, 0]}}\n  - {{name: jl, type: continuous, parent: b, child: l, origin: {{xyz: [0, 0.2, 0]}}, axis: [0, 1, 0]}}\n  - {{name: pan, type: revolute, parent: b, child: head, origin: {{xyz: [0, 0, 0.5]}}, axis: [0, 0, 1], limit: {{lower: -1, upper: 1}}}}\n  - {{name: j1, type: revolute, parent: b, child: arm, axis: [0, 1, 0], limit: {{lower: -1, upper: 1}}}}\nlocked:\n  pan: {p}\n"
    );
    let (_dir, path) = write_temp("lock", &yaml);
    let r = load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.arm_joints.len(), 1, "only j1 stays a coordinate");
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("locked at 0.7 rad by locked.pan")),
        "{:?}",
        r.warnings
    );
    let base = &r.links[r.base_link];
    let want = Vector3::new(0.2 * p.cos(), 0.2 * p.sin(), 0.5) / 2.0;
    assert!((base.com - want).norm() < 1e-15, "{} != {want}", base.com);
    assert!((base.mass - 2.0).abs() < 1e-15);
}

/// A partial override replaces only the fields it names and is listed among the warnings.
#[test]
fn a_partial_override_replaces_only_what_it_names() {
    let dir = repo().join("tests/robots/planar2");
    let (_dir, tmp) = write_temp(
        "override",
        &std::fs::read_to_string(dir.join("robot.yaml"))
            .unwrap()
            .replace(
                "urdf: robot.urdf",
                &format!("urdf: {}", dir.join("robot.urdf").display()),
            ),
    );
    let text = std::fs::read_to_string(&tmp).unwrap()
        + "links:\n  link2: {mass: 2.5, inertia: {izz: 0.03}}\n";
    std::fs::write(&tmp, text).unwrap();
    let before = load(&dir.join("robot.yaml")).unwrap();
    let after = load(&tmp).unwrap_or_else(|e| panic!("{e}"));
    let k = after.links.iter().position(|l| l.name == "link2").unwrap();
    assert_eq!(after.links[k].mass, 2.5);
    assert_eq!(after.links[k].com, before.links[k].com);
    assert_eq!(after.links[k].inertia[(2, 2)], 0.03);
    assert_eq!(
        after.links[k].inertia[(0, 0)],
        before.links[k].inertia[(0, 0)]
    );
    assert!(
        after
            .warnings
            .iter()
            .any(|w| w.contains("mass, inertia.izz replaced by the YAML's links.link2")),
        "{:?}",
        after.warnings
    );
}
