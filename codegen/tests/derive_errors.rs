//! Bad inputs to the derivation and broken models given to verification fail with errors
//! that name the element or the property and entry, never with a panic.

use codegen::Error;
use codegen::derive::{VerifyOptions, derive, verify_with};
use codegen::description::{Robot, load};
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::path::PathBuf;

fn diffdrive() -> Robot {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/robots/diffdrive/robot.yaml");
    load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn invalid_text(r: &Robot) -> String {
    match derive(r) {
        Err(e @ Error::Invalid { .. }) => e.to_string(),
        Err(e) => panic!("unexpected error kind: {e}"),
        Ok(_) => panic!("derivation accepted a bad robot"),
    }
}

#[test]
fn wheels_off_one_axle_are_rejected_with_the_rank() {
    let mut r = diffdrive();
    let left = r.left_wheel;
    r.joints[left].origin_translation.x += 0.05;
    let msg = invalid_text(&r);
    assert!(
        msg.contains("joint 'wheel_l_joint'") && msg.contains("rank 4"),
        "{msg}"
    );
}

#[test]
fn wheel_axis_not_along_y_is_rejected() {
    let mut r = diffdrive();
    let right = r.right_wheel;
    // A wheel whose spin axis is turned 30 degrees about z drives sideways.
    r.joints[right].origin_rotation = *Rotation3::from_axis_angle(&Vector3::z_axis(), 0.5).matrix();
    let msg = invalid_text(&r);
    assert!(
        msg.contains("joint 'wheel_r_joint'") && msg.contains("+y or -y"),
        "{msg}"
    );
}

#[test]
fn flipped_wheel_axis_gives_negative_sign() {
    let mut r = diffdrive();
    let left = r.left_wheel;
    r.joints[left].axis = -r.joints[left].axis;
    let d = derive(&r).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(d.geometry.wheel_signs, [1.0, -1.0]);
    assert!((d.geometry.axle_half_length - 0.15).abs() < 1e-15);
    assert_eq!(d.geometry.axle_offset, [-0.1, 0.0]);
}

fn property_error(e: Error) -> (String, String) {
    match e {
        Error::PropertyFailed {
            property, entry, ..
        } => (property, entry),
        other => panic!("unexpected error kind: {other}"),
    }
}

#[test]
fn tampered_coriolis_fails_skew_check_naming_the_entry() {
    let mut d = derive(&diffdrive()).unwrap_or_else(|e| panic!("{e}"));
    let a = &mut d.arena;
    let extra = a.sym("qd.theta");
    let old = d.c.get(2, 0);
    let bad = a.add(&[old, extra]);
    d.c.set(2, 0, bad);
    let opts = VerifyOptions {
        states: 50,
        ..Default::default()
    };
    let (property, entry) =
        property_error(verify_with(&mut d, &opts).expect_err("tampered C accepted"));
    assert_eq!(property, "Mdot - 2C skew");
    assert_eq!(entry, "(x, theta)");
}

#[test]
fn non_positive_definite_mass_fails() {
    let mut r = diffdrive();
    // A negative mass passes no loader, but a derivation handed one must still not emit.
    let base = r.base_link;
    r.links[base].mass = -40.0;
    r.links[base].inertia = Matrix3::from_diagonal(&Vector3::new(0.1, 0.25, 0.3));
    let mut d = derive(&r).unwrap_or_else(|e| panic!("{e}"));
    let opts = VerifyOptions {
        states: 10,
        ..Default::default()
    };
    let (property, _) =
        property_error(verify_with(&mut d, &opts).expect_err("indefinite M accepted"));
    assert_eq!(property, "M positive definite");
}

#[test]
fn zero_axis_and_non_finite_numbers_are_errors_not_panics() {
    let mut r = diffdrive();
    r.joints[0].axis = Vector3::zeros();
    assert!(invalid_text(&r).contains("joint axis is zero"));
    let mut r = diffdrive();
    r.links[0].com.x = f64::NAN;
    assert!(invalid_text(&r).contains("not finite"));
}
