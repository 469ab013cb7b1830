//! Descriptions with what vendor URDFs contain: each loads with exactly the repairs it needs,
//! passes verification, and matches the independent numeric oracle.
//!
//! `tests/robots/quirks/<case>/` holds one small URDF per quirk (tiny links with non-PSD inertia,
//! nearly axisymmetric wheels, a wheel centre of mass off its axis, rounded rpy, a mimic finger,
//! passive casters, a head on a branching prismatic torso, massless frame links, `<inertial>`
//! after `<visual>`, gazebo and transmission tags, missing package:// meshes) and
//! `expected_warnings.txt`, one substring per line that some warning must contain (an empty
//! file: no warning at all). The two vendor-like robots are `tests/robots/vendor11` (11
//! coordinates, five prismatic joints) and `model/robots/big13` (13 coordinates, prismatic torso
//! carrying a 7-DoF arm and a 2-DoF head). The oracle (`tests::oracle`, plain f64 rigid-body
//! dynamics) is built from the loaded, repaired description; M, C, G, A, S, B and the reduced
//! Mbar, Cbar, Gbar, Bbar evaluated from the derived expressions must agree with it at random
//! states, relative to each quantity's scale.

use codegen::derive::sample::Sampler;
use codegen::derive::{derive, verify};
use codegen::description::{Robot, load};
use codegen::expr::Id;
use codegen::expr::eval::Evaluator;
use nalgebra::DMatrix;
use std::path::{Path, PathBuf};
use tests::oracle::Oracle;
use tests::{QUANTITIES, error_floor};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Loads `yaml`, checks its warnings against `expected` (substrings; empty means none), derives,
/// verifies, and returns the worst relative difference from the oracle over `states` states.
fn check(yaml: &Path, expected: &[String], states: usize) -> f64 {
    let robot = load(yaml).unwrap_or_else(|e| panic!("{e}"));
    check_robot(yaml, &robot, expected, states)
}

/// [`check`] for an already loaded (possibly modified) robot.
fn check_robot(yaml: &Path, robot: &Robot, expected: &[String], states: usize) -> f64 {
    if expected.is_empty() {
        assert!(
            robot.warnings.is_empty(),
            "{}: unexpected warnings {:#?}",
            yaml.display(),
            robot.warnings
        );
    }
    for want in expected {
        assert!(
            robot.warnings.iter().any(|w| w.contains(want.as_str())),
            "{}: no warning contains '{want}': {:#?}",
            yaml.display(),
            robot.warnings
        );
    }
    let mut d = derive(robot).unwrap_or_else(|e| panic!("{e}"));
    verify(&mut d).unwrap_or_else(|e| panic!("{e}"));
    let oracle = Oracle::new(robot);
    let mats = [
        &d.m, &d.c, &d.g, &d.a, &d.s, &d.b, &d.mbar, &d.cbar, &d.gbar, &d.bbar,
    ];
    // The recursive Newton-Euler bias b = C qd + G follows the matrices (its own derivation, checked
    // against the oracle's C qd + G).
    let outs: Vec<Id> = mats
        .iter()
        .flat_map(|m| m.data.iter().copied())
        .chain(d.bias.data.iter().copied())
        .collect();
    let ev = Evaluator::new(&d.arena, &outs);
    let mut sampler = Sampler::new(&d, 11);
    let mut worst = 0.0f64;
    for _ in 0..states {
        let env = sampler.next_state();
        let vals = ev.eval_map(&env).unwrap_or_else(|e| panic!("{e}"));
        let mut off = 0;
        let got: Vec<DMatrix<f64>> = mats
            .iter()
            .map(|m| {
                let x = DMatrix::from_row_slice(m.rows, m.cols, &vals[off..off + m.data.len()]);
                off += m.data.len();
                x
            })
            .collect();
        let pick = |syms: &[Id]| -> Vec<f64> { syms.iter().map(|s| env[s]).collect() };
        let (q, qd, nu) = (pick(&d.q), pick(&d.qd), pick(&d.nu));
        let col = |v: nalgebra::DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
        let want = [
            oracle.m(&q),
            oracle.c(&q, &qd),
            col(oracle.g(&q)),
            oracle.a(&q),
            oracle.s(&q),
            oracle.b(&q),
            oracle.mbar(&q),
            oracle.cbar(&q, &nu),
            col(oracle.gbar(&q)),
            oracle.bbar(&q),
        ];
        let qd_max = qd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let nu_max = nu.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let bias = nalgebra::DVector::from_column_slice(&vals[off..off + d.bias.data.len()]);
        let want_bias = &want[1] * nalgebra::DVector::from_column_slice(&qd) + &want[2];
        let bias_floor = want[0].amax() * (qd_max * qd_max + 1e-3);
        let r = (&bias - &want_bias).amax() / want_bias.amax().max(bias_floor);
        assert!(r.is_finite(), "{}: the bias is not finite", yaml.display());
        worst = worst.max(r);
        let names = QUANTITIES;
        for (k, (x, y)) in got.iter().zip(&want).enumerate() {
            let floor = error_floor(names[k], want[0].amax(), want[6].amax(), qd_max, nu_max);
            let r = (x - y).amax() / y.amax().max(floor);
            assert!(
                r.is_finite(),
                "{}: {} is not finite",
                yaml.display(),
                names[k]
            );
            worst = worst.max(r);
        }
    }
    worst
}

fn expected_warnings(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("expected_warnings.txt"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(str::to_owned)
        .collect()
}

#[test]
fn every_quirk_generates_and_matches_the_oracle() {
    let dir = repo().join("tests/robots/quirks");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.is_dir())
        .collect();
    cases.sort();
    assert!(cases.len() >= 12, "only {} quirk cases", cases.len());
    for case in cases {
        let worst = check(&case.join("robot.yaml"), &expected_warnings(&case), 20);
        eprintln!("{}: worst relative difference {worst:.2e}", case.display());
        assert!(worst < 1e-9, "{}: {worst:e} >= 1e-9", case.display());
    }
}

/// The 11-coordinate vendor-like robot: warnings only, verified, within 1e-7 of the oracle.
#[test]
fn vendor11_generates_with_repairs_and_matches_the_oracle() {
    let dir = repo().join("tests/robots/vendor11");
    let worst = check(&dir.join("robot.yaml"), &expected_warnings(&dir), 10);
    eprintln!("vendor11: worst relative difference {worst:.2e}");
    assert!(worst < 1e-7, "vendor11: {worst:e} >= 1e-7");
}

/// The 13-coordinate vendor-like robot (the checked-in big13): the same.
#[test]
fn big13_generates_with_repairs_and_matches_the_oracle() {
    let dir = repo().join("model/robots/big13");
    let expected = expected_warnings(&dir);
    let worst = check(&dir.join("robot.yaml"), &expected, 10);
    eprintln!("big13: worst relative difference {worst:.2e}");
    assert!(worst < 1e-7, "big13: {worst:e} >= 1e-7");
}

/// The verifier's tolerances are relative to each matrix's entry scale: a 100 kg base whose arm
/// ends in a 1e-6 kg moving link verifies at the default 1e-10 and still matches the oracle.
#[test]
fn masses_from_1e_minus_6_to_1e2_kg_verify() {
    let yaml = repo().join("tests/robots/quirks/tiny_non_psd/robot.yaml");
    let mut robot = load(&yaml).unwrap_or_else(|e| panic!("{e}"));
    let base = robot.base_link;
    robot.links[base].mass = 100.0;
    robot.links[base].inertia *= 100.0 / 12.0;
    let tip = robot.joints[*robot.arm_joints.last().expect("an arm")].child;
    let scale = 1e-6 / robot.links[tip].mass;
    robot.links[tip].mass = 1e-6;
    robot.links[tip].inertia *= scale;
    let masses: Vec<f64> = robot.links.iter().map(|l| l.mass).collect();
    let expected = expected_warnings(&repo().join("tests/robots/quirks/tiny_non_psd"));
    let worst = check_robot(&yaml, &robot, &expected, 20);
    eprintln!("masses {masses:?}: worst relative difference {worst:.2e}");
    assert!(worst < 1e-9, "{worst:e}");
}

/// A repair prints one line per change, and only once.
#[test]
fn each_repair_is_reported_once_on_one_line() {
    let robot = load(&repo().join("tests/robots/quirks/tiny_non_psd/robot.yaml"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.warnings.len(), 2, "{:#?}", robot.warnings);
    for w in &robot.warnings {
        assert!(!w.contains('\n'), "{w}");
    }
    assert_ne!(robot.warnings[0], robot.warnings[1]);
}

/// A Coriolis matrix corrupted by a term carried by one body (C[3][3] += m_link2 qd_3, so
/// N + N^T gains -4 m_link2 qd_3 on its diagonal) fails verification, and the message names the
/// property, the tolerance, the terms of the entry and `link2` as the body carrying the residual.
#[test]
fn a_verification_failure_names_the_dominant_body_and_the_tolerance() {
    let robot = load(&repo().join("tests/robots/quirks/prismatic_torso/robot.yaml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut d = derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let mass = d
        .params
        .iter()
        .find(|p| p.field == "m_link2")
        .expect("symbolic mass of link2")
        .symbol;
    let extra = d.arena.mul(&[mass, d.qd[3]]);
    let entry = d.arena.add(&[d.c.get(3, 3), extra]);
    d.c.set(3, 3, entry);
    let e = verify(&mut d)
        .expect_err("a corrupted C must fail")
        .to_string();
    eprintln!("{e}");
    for want in [
        "property 'Mdot - 2C skew' fails at entry (",
        "> tolerance 1.0e-10",
        "against the entry scale",
        "Mdot[3][3] = ",
        "link 'link2' carries 100% of the residual",
    ] {
        assert!(e.contains(want), "'{want}' missing from: {e}");
    }
}

/// A coordinate that moves nothing (the last arm link emptied behind the loader's back) leaves M
/// singular; the failure names the coordinate that dominates the null direction.
#[test]
fn a_singular_mass_matrix_names_the_coordinate_that_moves_nothing() {
    let mut robot = load(&repo().join("tests/robots/quirks/prismatic_torso/robot.yaml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let tip = robot.joints[*robot.arm_joints.last().expect("an arm")].child;
    robot.links[tip].mass = 0.0;
    robot.links[tip].inertia = nalgebra::Matrix3::zeros();
    let mut d = derive(&robot).unwrap_or_else(|e| panic!("{e}"));
    let e = verify(&mut d)
        .expect_err("a singular M must fail")
        .to_string();
    eprintln!("{e}");
    for want in [
        "property 'M positive definite'",
        "smallest eigenvalue",
        "100% along 'elbow'",
    ] {
        assert!(e.contains(want), "'{want}' missing from: {e}");
    }
}
