//! Closed forms the derivation must reproduce exactly (normal-form equality):
//! docs/design.md's classic differential-drive M, A, S, B, with and without the wheel-spin
//! terms, and Spong, Hutchinson and Vidyasagar's planar two-link M, C, G (ch. 7).

use codegen::derive::{Derived, derive};
use codegen::description::load;
use codegen::expr::nf::{NfLimits, equal};
use codegen::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn derived(rel: &str) -> Derived {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(rel);
    let robot = load(&path).unwrap_or_else(|e| panic!("{e}"));
    derive(&robot).unwrap_or_else(|e| panic!("{e}"))
}

fn sym(a: &mut Arena, name: &str) -> Id {
    assert!(
        a.symbols().contains_key(name),
        "derivation created no symbol {name}"
    );
    a.sym(name)
}

/// Binds the named parameter symbols to the given expressions in `m`.
fn specialise(a: &mut Arena, m: &Matrix, binds: &[(&str, Id)]) -> Matrix {
    let map: BTreeMap<Id, Id> = binds.iter().map(|&(n, v)| (sym(a, n), v)).collect();
    Matrix {
        rows: m.rows,
        cols: m.cols,
        data: a.substitute(&m.data, &map),
    }
}

fn assert_equal(a: &Arena, what: &str, got: &Matrix, want: &[Vec<Id>]) {
    assert_eq!(got.rows, want.len(), "{what}: rows");
    for (i, row) in want.iter().enumerate() {
        assert_eq!(got.cols, row.len(), "{what}: cols");
        for (j, &w) in row.iter().enumerate() {
            let ok = equal(a, got.get(i, j), w, &NfLimits::default())
                .expect("normal form within limits");
            assert!(ok, "{what}[{i}][{j}] differs from the closed form");
        }
    }
}

/// Zero for every named parameter of `links` in `fields`.
fn zeros(a: &mut Arena, links: &[&str], fields: &[&str]) -> Vec<(String, Id)> {
    let z = a.num(0.0);
    links
        .iter()
        .flat_map(|l| fields.iter().map(move |f| (format!("p.{f}_{l}"), z)))
        .collect()
}

/// The classic model for d = 0.1, l = 0.15 (docs/design.md "Reference models"), with the wheel
/// spin inertia I_w = p.iyy_wheel_r when `spin` is set (identical wheels of mass m_w, vertical
/// moment izz_w, centres at (-d, -+l): m = m_b + 2 m_w, I = I_b + m_b d^2 + 2 izz_w + 2 m_w (d^2 + l^2)).
fn check_diffdrive(rel: &str, spin: bool) {
    let mut d = derived(rel);
    let a = &mut d.arena;
    let (d0, l) = (0.1, 0.15);
    let th = sym(a, "q.theta");
    let (c, s) = (a.cos(th), a.sin(th));
    let r = sym(a, "p.r");
    // The base's mass centre on the axle, d behind the reference point; products of inertia 0.
    let mut binds = zeros(
        a,
        &["base_link", "wheel_r", "wheel_l"],
        &["cy", "cz", "ixy", "ixz", "iyz"],
    );
    binds.extend(zeros(a, &["wheel_r", "wheel_l"], &["cx"]));
    binds.push(("p.cx_base_link".into(), a.num(-d0)));
    if spin {
        // Identical wheels: the left one's parameters are the right one's.
        for f in ["m", "ixx", "iyy", "izz"] {
            let v = sym(a, &format!("p.{f}_wheel_r"));
            binds.push((format!("p.{f}_wheel_l"), v));
        }
    } else {
        binds.extend(zeros(
            a,
            &["wheel_r", "wheel_l"],
            &["m", "ixx", "iyy", "izz"],
        ));
    }
    let binds_ref: Vec<(&str, Id)> = binds.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let m = specialise(a, &d.m, &binds_ref);
    let mb = sym(a, "p.m_base_link");
    let izz = sym(a, "p.izz_base_link");
    // m, and I about the reference point: I_c + m d^2 (+ wheels' own izz and m_w (d^2 + l^2)).
    let (mass, inertia) = if spin {
        let (mw, zw) = (sym(a, "p.m_wheel_r"), sym(a, "p.izz_wheel_r"));
        let mass = a.add(&[mb, mw, mw]);
        let (kd, kdl) = (a.num(d0 * d0), a.num(2.0 * (d0 * d0 + l * l)));
        let t = [izz, a.mul(&[kd, mb]), zw, zw, a.mul(&[kdl, mw])];
        (mass, a.add(&t))
    } else {
        let kd = a.num(d0 * d0);
        let t = [izz, a.mul(&[kd, mb])];
        (mb, a.add(&t))
    };
    let dn = a.num(d0);
    let mds = a.mul(&[mass, dn, s]);
    let mdc0 = a.mul(&[mass, dn, c]);
    let mdc = a.neg(mdc0);
    let z = a.num(0.0);
    let mut want = vec![
        vec![mass, z, mds],
        vec![z, mass, mdc],
        vec![mds, mdc, inertia],
    ];
    if spin {
        // + 2 I_w / r^2 [[c^2, s c, 0], [s c, s^2, 0], [0, 0, l^2]].
        let iw = sym(a, "p.iyy_wheel_r");
        let two = a.num(2.0);
        let r2 = a.pow(r, -2);
        let k = a.mul(&[two, iw, r2]);
        let cc = a.mul(&[k, c, c]);
        let sc = a.mul(&[k, s, c]);
        let ss = a.mul(&[k, s, s]);
        let ll = a.num(l * l);
        let kll = a.mul(&[k, ll]);
        for (i, j, e) in [(0, 0, cc), (0, 1, sc), (1, 0, sc), (1, 1, ss), (2, 2, kll)] {
            want[i][j] = a.add(&[want[i][j], e]);
        }
    }
    assert_equal(a, "M", &m, &want);
    // A = [-sin, cos, -d]; S = [[cos, -d sin], [sin, d cos], [0, 1]].
    let (ns, nd) = (a.neg(s), a.num(-d0));
    assert_equal(a, "A", &d.a, &[vec![ns, c, nd]]);
    let one = a.num(1.0);
    let nds = a.mul(&[nd, s]);
    let dc = a.mul(&[dn, c]);
    assert_equal(a, "S", &d.s, &[vec![c, nds], vec![s, dc], vec![z, one]]);
    // B_v = (1/r) [[cos, cos], [sin, sin], [l, -l]].
    let ri = a.pow(r, -1);
    let (cr, sr) = (a.mul(&[c, ri]), a.mul(&[s, ri]));
    let (ln, lneg) = (a.num(l), a.num(-l));
    let (lr, lnr) = (a.mul(&[ln, ri]), a.mul(&[lneg, ri]));
    assert_equal(a, "B", &d.b, &[vec![cr, cr], vec![sr, sr], vec![lr, lnr]]);
}

#[test]
fn diffdrive_reproduces_classic_model_with_wheel_spin() {
    check_diffdrive("tests/robots/diffdrive/robot.yaml", true);
}

#[test]
fn diffdrive_reproduces_classic_model_without_wheel_spin() {
    check_diffdrive("tests/robots/diffdrive_nowheel/robot.yaml", false);
}

/// The arm block of M, C (base at rest) and G of the planar two-link arm:
/// M11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I1 + I2, M12 = m2 (lc2^2 + l1 lc2 cos q2) + I2,
/// M22 = m2 lc2^2 + I2; h = -m2 l1 lc2 sin q2, C = [[h qd2, h (qd1 + qd2)], [-h qd1, 0]];
/// G1 = (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2), G2 = m2 lc2 g cos(q1 + q2).
#[test]
fn planar_two_link_reproduces_spong() {
    let mut d = derived("tests/robots/planar2/robot.yaml");
    let a = &mut d.arena;
    let (l1, g) = (0.5, 9.81);
    let mut binds = zeros(a, &["link1", "link2"], &["cy", "cz", "ixy", "ixz", "iyz"]);
    for v in ["qd.x", "qd.y", "qd.theta"] {
        binds.push((v.into(), a.num(0.0)));
    }
    let binds_ref: Vec<(&str, Id)> = binds.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    // The arm occupies rows and columns 3.. of q = (x, y, theta, q1, q2).
    let block = |m: &Matrix, cols: usize, c0: usize| Matrix {
        rows: 2,
        cols,
        data: (0..2)
            .flat_map(|i| (0..cols).map(move |j| m.get(3 + i, c0 + j)))
            .collect(),
    };
    let m = specialise(a, &block(&d.m, 2, 3), &binds_ref);
    let c = specialise(a, &block(&d.c, 2, 3), &binds_ref);
    let gv = specialise(a, &block(&d.g, 1, 0), &binds_ref);
    let [m1, m2, lc1, lc2, i1, i2] = [
        "p.m_link1",
        "p.m_link2",
        "p.cx_link1",
        "p.cx_link2",
        "p.iyy_link1",
        "p.iyy_link2",
    ]
    .map(|n| sym(a, n));
    let [q1, q2, qd1, qd2] =
        ["q.shoulder", "q.elbow", "qd.shoulder", "qd.elbow"].map(|n| sym(a, n));
    let (c2, s2) = (a.cos(q2), a.sin(q2));
    let l1n = a.num(l1);
    let m11 = {
        let t = [
            a.mul(&[m1, lc1, lc1]),
            a.mul(&[m2, l1n, l1n]),
            a.mul(&[m2, lc2, lc2]),
            {
                let two = a.num(2.0);
                a.mul(&[two, m2, l1n, lc2, c2])
            },
            i1,
            i2,
        ];
        a.add(&t)
    };
    let m12 = {
        let t = [a.mul(&[m2, lc2, lc2]), a.mul(&[m2, l1n, lc2, c2]), i2];
        a.add(&t)
    };
    let m22 = {
        let t = [a.mul(&[m2, lc2, lc2]), i2];
        a.add(&t)
    };
    assert_equal(a, "M arm block", &m, &[vec![m11, m12], vec![m12, m22]]);
    let h = {
        let k = a.num(-l1);
        a.mul(&[k, m2, lc2, s2])
    };
    let z = a.num(0.0);
    let qsum = a.add(&[qd1, qd2]);
    let hq2 = a.mul(&[h, qd2]);
    let hqs = a.mul(&[h, qsum]);
    let hq1 = a.mul(&[h, qd1]);
    let nhq1 = a.neg(hq1);
    assert_equal(a, "C arm block", &c, &[vec![hq2, hqs], vec![nhq1, z]]);
    let gn = a.num(g);
    let q12 = a.add(&[q1, q2]);
    let (c1, c12) = (a.cos(q1), a.cos(q12));
    let g2 = a.mul(&[m2, lc2, gn, c12]);
    let g1 = {
        let m1lc1 = a.mul(&[m1, lc1]);
        let m2l1 = a.mul(&[m2, l1n]);
        let sum = a.add(&[m1lc1, m2l1]);
        let t = [a.mul(&[sum, gn, c1]), g2];
        a.add(&t)
    };
    assert_equal(a, "G arm block", &gv, &[vec![g1], vec![g2]]);
}
