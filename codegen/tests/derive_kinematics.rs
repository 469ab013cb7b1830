//! The symbolic building blocks of the kinematics against nalgebra's own rotations and cross products.

use codegen::derive::kinematics::{axis_rotation, cross};
use codegen::expr::Arena;
use codegen::expr::eval::Evaluator;
use nalgebra::{Rotation3, Unit, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn rodrigues_matches_nalgebra(ax in -1.0f64..1.0, ay in -1.0f64..1.0, az in -1.0f64..1.0, q in -7.0f64..7.0) {
        let k = Vector3::new(ax, ay, az);
        prop_assume!(k.norm() > 1e-3);
        let k = k.normalize();
        let mut a = Arena::default();
        let qs = a.sym("q");
        let r = axis_rotation(&mut a, &k, qs);
        let ev = Evaluator::new(&a, &r.data);
        let got = ev.eval(&[q]);
        let want = Rotation3::from_axis_angle(&Unit::new_normalize(k), q);
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((got[i * 3 + j] - want[(i, j)]).abs() < 1e-14, "R[{i}][{j}]");
            }
        }
    }

    #[test]
    fn cross_matches_nalgebra(u in prop::array::uniform3(-3.0f64..3.0), v in prop::array::uniform3(-3.0f64..3.0)) {
        let mut a = Arena::default();
        let us = [a.sym("u0"), a.sym("u1"), a.sym("u2")];
        let vs = [a.sym("v0"), a.sym("v1"), a.sym("v2")];
        let w = cross(&mut a, &us, &vs);
        let ev = Evaluator::new(&a, &w);
        // Inputs are sorted by id: u0..u2 then v0..v2.
        let got = ev.eval(&[u[0], u[1], u[2], v[0], v[1], v[2]]);
        let want = Vector3::from(u).cross(&Vector3::from(v));
        for k in 0..3 {
            prop_assert!((got[k] - want[k]).abs() < 1e-12);
        }
    }
}
