//! The trig-polynomial normal form: exact zeros on rotation identities, nonzero otherwise.

use codegen::expr::nf::{self, NfError, NfLimits};
use codegen::expr::{Arena, Evaluator, Id, Matrix};
use proptest::prelude::*;

/// Elementary rotation about axis 0 (x), 1 (y) or 2 (z) by the angle expression `t`.
fn rot(a: &mut Arena, axis: usize, t: Id) -> Matrix {
    let (c, s) = (a.cos(t), a.sin(t));
    let ns = a.neg(s);
    let (o, z) = (a.num(1.0), a.num(0.0));
    let data = match axis {
        0 => vec![o, z, z, z, c, ns, z, s, c],
        1 => vec![c, z, s, z, o, z, ns, z, c],
        _ => vec![c, ns, z, s, c, z, z, z, o],
    };
    Matrix {
        rows: 3,
        cols: 3,
        data,
    }
}

fn all_zero(a: &Arena, m: &Matrix) -> bool {
    m.data
        .iter()
        .all(|&e| nf::is_zero(a, e, &NfLimits::default()).unwrap())
}

#[test]
fn rotation_composition_is_exact() {
    let mut a = Arena::default();
    let (x, y) = (a.sym("a"), a.sym("b"));
    let xy = a.add(&[x, y]);
    for axis in 0..3 {
        let (ra, rb, rab) = (
            rot(&mut a, axis, x),
            rot(&mut a, axis, y),
            rot(&mut a, axis, xy),
        );
        let prod = ra.mul(&mut a, &rb);
        let d = prod.sub(&mut a, &rab);
        assert!(all_zero(&a, &d), "R(a)R(b) - R(a+b) about axis {axis}");
        // Exact, not merely within tolerance: the identity has only exact constants.
        assert!(
            d.data
                .iter()
                .all(|&e| nf::is_zero_exact(&a, e, &NfLimits::default()).unwrap())
        );
    }
}

#[test]
fn zyx_rotation_is_orthogonal() {
    let mut a = Arena::default();
    let (p, q, r) = (a.sym("a"), a.sym("b"), a.sym("c"));
    let (rz, ry, rx) = (rot(&mut a, 2, p), rot(&mut a, 1, q), rot(&mut a, 0, r));
    let rzy = rz.mul(&mut a, &ry);
    let rr = rzy.mul(&mut a, &rx);
    let rtr = rr.transpose().mul(&mut a, &rr);
    let i3 = Matrix::identity(&mut a, 3);
    let d = rtr.sub(&mut a, &i3);
    assert!(all_zero(&a, &d), "R^T R - I");
    let rrt = rr.mul(&mut a, &rr.transpose());
    let d = rrt.sub(&mut a, &i3);
    assert!(all_zero(&a, &d), "R R^T - I");
    // And it is not the identity itself: R - I is nonzero.
    let d = rr.sub(&mut a, &i3);
    assert!(!all_zero(&a, &d));
}

#[test]
fn multiple_angles_and_exact_quarter_turns() {
    let mut a = Arena::default();
    let x = a.sym("x");
    let l = NfLimits::default();
    // sin(3x) = 3 sin x - 4 sin^3 x.
    let three = a.num(3.0);
    let x3 = a.mul(&[three, x]);
    let s3 = a.sin(x3);
    let sx = a.sin(x);
    let t1 = a.mul(&[three, sx]);
    let cube = a.pow(sx, 3);
    let m4 = a.num(-4.0);
    let t2 = a.mul(&[m4, cube]);
    let rhs = a.add(&[t1, t2]);
    assert!(nf::equal(&a, s3, rhs, &l).unwrap());
    // cos(x + pi/2) = -sin x, exactly.
    let h = a.num(std::f64::consts::FRAC_PI_2);
    let xh = a.add(&[x, h]);
    let c = a.cos(xh);
    let ns = a.neg(sx);
    assert!(nf::equal(&a, c, ns, &l).unwrap());
    // cos(x - 2y) expands by the addition formulas.
    let y = a.sym("y");
    let m2 = a.num(-2.0);
    let y2 = a.mul(&[m2, y]);
    let arg = a.add(&[x, y2]);
    let lhs = a.cos(arg);
    let two = a.num(2.0);
    let ty = a.mul(&[two, y]);
    let (cx, c2y, s2y) = (a.cos(x), a.cos(ty), a.sin(ty));
    let p1 = a.mul(&[cx, c2y]);
    let p2 = a.mul(&[sx, s2y]);
    let rhs = a.add(&[p1, p2]);
    assert!(nf::equal(&a, lhs, rhs, &l).unwrap());
    // A generic constant offset is its own angle: sin(x + 0.3)^2 + cos(x + 0.3)^2 = 1 still holds.
    let k = a.num(0.3);
    let xk = a.add(&[x, k]);
    let (s, c) = (a.sin(xk), a.cos(xk));
    let (s2, c2) = (a.pow(s, 2), a.pow(c, 2));
    let one = a.num(1.0);
    let sum = a.add(&[s2, c2]);
    assert!(nf::equal(&a, sum, one, &l).unwrap());
}

#[test]
fn laurent_monomials_and_errors() {
    let mut a = Arena::default();
    let (r, x, y) = (a.sym("r"), a.sym("x"), a.sym("y"));
    let l = NfLimits::default();
    // (x/r) * r - x = 0 with the negative power of a symbol.
    let q = a.div(x, r);
    let back = a.mul(&[q, r]);
    assert!(nf::equal(&a, back, x, &l).unwrap());
    // 1/(x + y) is not a polynomial.
    let s = a.add(&[x, y]);
    let inv = a.pow(s, -1);
    assert!(matches!(
        nf::is_zero(&a, inv, &l),
        Err(NfError::Unsupported { .. })
    ));
    // sin(x y) has a non-linear argument.
    let xy = a.mul(&[x, y]);
    let sxy = a.sin(xy);
    assert!(matches!(
        nf::is_zero(&a, sxy, &l),
        Err(NfError::Unsupported { .. })
    ));
    // (x + y + 1)^40 has 861 terms: past a limit of 500 the caller learns so.
    let one = a.num(1.0);
    let s1 = a.add(&[x, y, one]);
    let big = a.pow(s1, 40);
    assert!(matches!(
        nf::is_zero(&a, big, &NfLimits { max_terms: 500 }),
        Err(NfError::TooLarge { limit: 500 })
    ));
    assert_eq!(nf::term_count(&a, big, &l).unwrap(), 861);
}

#[test]
fn folding_residue_is_cancellation_not_a_term() {
    // (0.1 * 0.2) * 0.3 and 0.1 * (0.2 * 0.3) differ by an ulp in f64.
    let (p1, p2) = ((0.1 * 0.2) * 0.3, 0.1 * (0.2 * 0.3));
    assert_ne!(p1, p2);
    let mut a = Arena::default();
    let x = a.sym("x");
    let l = NfLimits::default();
    let (c1, c2) = (a.num(p1), a.num(p2));
    // The arena snaps a like-term sum that cancels to rounding level to an exact 0.
    let (t1, t2) = (a.mul(&[c1, x]), a.mul(&[c2, x]));
    let d = a.sub(t1, t2);
    assert_eq!(a.as_num(d), Some(0.0));
    // Inside the normal form: p1 sin^2 x + p1 cos^2 x - p2 cancels only after reduction.
    let (s, c) = (a.sin(x), a.cos(x));
    let (s2, c2x) = (a.pow(s, 2), a.pow(c, 2));
    let pyth = a.add(&[s2, c2x]);
    let lhs = a.mul(&[c1, pyth]);
    let e = a.sub(lhs, c2);
    assert!(nf::is_zero(&a, e, &l).unwrap());
    assert!(!nf::is_zero_exact(&a, e, &l).unwrap());
    // A genuinely small term is not cancellation.
    let tiny = a.num(1e-20);
    let t = a.mul(&[tiny, x]);
    assert!(!nf::is_zero(&a, t, &l).unwrap());
}

/// A random trig polynomial: sums of products of symbols and sin/cos of
/// small integer combinations of three angles.
/// Terms of a random trig polynomial: (coefficient, factors (kind, angle multiple, power)).
type PolySpec = Vec<(i32, Vec<(usize, i32, i32)>)>;

fn trig_poly() -> impl Strategy<Value = PolySpec> {
    // Each term: integer coefficient, and factors (kind 0..5, angle combination, power).
    let factor = (0usize..5, -2i32..=2, 1i32..=2);
    prop::collection::vec((-3i32..=3, prop::collection::vec(factor, 1..4)), 1..5)
}

fn build_poly(a: &mut Arena, spec: &PolySpec, s: &[Id]) -> Id {
    let mut terms = Vec::new();
    for (c, factors) in spec {
        let mut fs = vec![a.num(f64::from(*c))];
        for &(kind, k, p) in factors {
            let kn = a.num(f64::from(k));
            let ks = a.mul(&[kn, s[1]]);
            let arg = a.add(&[s[0], ks]);
            let f = match kind {
                0 => a.sin(arg),
                1 => a.cos(arg),
                2 => a.sin(s[2]),
                3 => s[3],
                _ => a.pow(s[3], -1),
            };
            fs.push(a.pow(f, p));
        }
        terms.push(a.mul(&fs));
    }
    a.add(&terms)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// The normal form's verdict agrees with evaluation: zero exactly when the
    /// expression vanishes at random points (identities are planted by
    /// subtracting an expanded copy built with the Pythagorean identity).
    #[test]
    fn verdict_agrees_with_evaluation(spec in trig_poly(), plant in any::<bool>(), pts in prop::collection::vec(0.3f64..1.7, 12)) {
        let mut a = Arena::default();
        let s: Vec<Id> = ["a", "b", "c", "r"].iter().map(|n| a.sym(n)).collect();
        let e = build_poly(&mut a, &spec, &s);
        let e = if plant {
            // e * (sin^2 c + cos^2 c) - e is an identity the arena does not simplify.
            let (sc, cc) = (a.sin(s[2]), a.cos(s[2]));
            let (s2, c2) = (a.pow(sc, 2), a.pow(cc, 2));
            let pyth = a.add(&[s2, c2]);
            let ep = a.mul(&[e, pyth]);
            a.sub(ep, e)
        } else {
            e
        };
        let zero = nf::is_zero(&a, e, &NfLimits::default()).unwrap();
        let ev = Evaluator::new(&a, &[e]);
        let vals: Vec<f64> = pts.chunks(4).map(|p| {
            let vals: Vec<f64> = ev.inputs().iter().map(|&id| p[s.iter().position(|&x| x == id).unwrap()]).collect();
            ev.eval(&vals)[0]
        }).collect();
        let numerically_zero = vals.iter().all(|v| v.abs() < 1e-9);
        prop_assert_eq!(zero, numerically_zero, "values {:?}", vals);
        if plant {
            prop_assert!(zero);
        }
    }
}

#[test]
fn zero_kind_tells_exact_cancellation_from_rounding_level_cancellation() {
    let mut a = Arena::default();
    let (x, t) = (a.sym("x"), a.sym("t"));
    let lim = NfLimits::default();
    // sin^2 t + cos^2 t - 1 cancels exactly in the normal form.
    let (s, c) = (a.sin(t), a.cos(t));
    let (s2, c2, m1) = (a.pow(s, 2), a.pow(c, 2), a.num(-1.0));
    let pythagoras = a.add(&[s2, c2, m1]);
    assert_eq!(
        nf::zero_kind(&a, pythagoras, &lim),
        Ok(Some(nf::Zero::Exact))
    );
    // 0.3 sin^2 t + 0.3 cos^2 t - (0.1 + 0.2): the f64 sum 0.1 + 0.2 is one ulp above 0.3, which
    // the exact coefficient keeps and the rounding-level test accepts (the arena cannot see the
    // cancellation, which needs sin^2 + cos^2 = 1).
    let (k1, k2, k3) = (a.num(0.1), a.num(0.2), a.num(0.3));
    let sum = a.add(&[k1, k2]);
    let minus_sum = a.neg(sum);
    let terms = [a.mul(&[k3, s2]), a.mul(&[k3, c2]), minus_sum];
    let ulp = a.add(&terms);
    assert_eq!(
        nf::zero_kind(&a, ulp, &lim),
        Ok(Some(nf::Zero::ToRounding)),
        "{:?}",
        a.node(ulp)
    );
    assert!(!nf::is_zero_exact(&a, ulp, &lim).unwrap());
    // A genuinely small term is no cancellation.
    let tiny = a.num(1e-20);
    let small = a.mul(&[tiny, x]);
    assert_eq!(nf::zero_kind(&a, small, &lim), Ok(None));
}
