//! The kinematic law against the Lyapunov identity V1dot = -k1 e1^2 - (k3/k2) v_r sin^2 e3 (v = v_c),
//! with V1dot computed independently from world-frame motion of the robot and the reference.

use controller::kinematics::{
    error_rate, lyapunov_v1, tracking_error, velocity_command, velocity_command_rate,
};
use proptest::prelude::*;

/// e = Gamma(theta) (p_r - p) and its time derivative from world-frame velocities, by the product rule.
fn error_and_rate(
    p: [f64; 3],
    pr: [f64; 3],
    v: f64,
    w: f64,
    vr: f64,
    wr: f64,
) -> ([f64; 3], [f64; 3]) {
    let (s, c) = p[2].sin_cos();
    let (dx, dy) = (pr[0] - p[0], pr[1] - p[1]);
    let (dxd, dyd) = (vr * pr[2].cos() - v * c, vr * pr[2].sin() - v * s);
    let e = [c * dx + s * dy, -s * dx + c * dy, pr[2] - p[2]];
    let ed = [
        -s * w * dx + c * w * dy + c * dxd + s * dyd,
        -c * w * dx - s * w * dy - s * dxd + c * dyd,
        wr - w,
    ];
    (e, ed)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn v1_decreases_as_designed(
        x in -10.0..10.0f64, y in -10.0..10.0f64, th in -3.1..3.1f64,
        ex in -2.0..2.0f64, ey in -2.0..2.0f64, eth in -3.0..3.0f64,
        vr in 0.05..2.0f64, wr in -1.0..1.0f64,
        k1 in 0.1..20.0f64, k2 in 0.1..20.0f64, k3 in 0.1..20.0f64,
    ) {
        let p = [x, y, th];
        let pr = [x + ex, y + ey, th + eth];
        let e = tracking_error(&p, &pr);
        let [vc, wc] = velocity_command(&e, vr, wr, [k1, k2, k3]);
        let (e_ind, ed) = error_and_rate(p, pr, vc, wc, vr, wr);
        for i in 0..3 {
            prop_assert!((e[i] - e_ind[i]).abs() < 1e-12, "e{} {} vs {}", i + 1, e[i], e_ind[i]);
        }
        let v1dot = e_ind[0] * ed[0] + e_ind[1] * ed[1] + e_ind[2].sin() * ed[2] / k2;
        let expected = -k1 * e_ind[0].powi(2) - k3 / k2 * vr * e_ind[2].sin().powi(2);
        let scale = 1.0 + expected.abs();
        prop_assert!((v1dot - expected).abs() <= 1e-9 * scale, "V1dot {} vs {}", v1dot, expected);

        // The crate's error kinematics agree with the product-rule derivative.
        let ed_crate = error_rate(&e, vc, wc, vr, wr);
        for i in 0..3 {
            prop_assert!((ed_crate[i] - ed[i]).abs() < 1e-9 * (1.0 + ed[i].abs()));
        }
    }

    #[test]
    fn command_rate_matches_finite_differences(
        th in -3.1..3.1f64, ex in -1.0..1.0f64, ey in -1.0..1.0f64, eth in -1.5..1.5f64,
        v in -1.0..1.0f64, w in -1.0..1.0f64, vr in 0.1..1.5f64, vrd in -0.5..0.5f64, wr in -0.5..0.5f64, wrd in -0.5..0.5f64,
    ) {
        // Move robot and reference for +-h along straight-line world motion and difference v_c(t).
        let k = [10.0, 5.0, 5.0];
        let h = 1e-6;
        let p0 = [0.3, -0.2, th];
        let pr0 = [0.3 + ex, -0.2 + ey, th + eth];
        let at = |t: f64| {
            let p = [p0[0] + v * p0[2].cos() * t, p0[1] + v * p0[2].sin() * t, p0[2] + w * t];
            let pr = [pr0[0] + vr * pr0[2].cos() * t, pr0[1] + vr * pr0[2].sin() * t, pr0[2] + wr * t];
            velocity_command(&tracking_error(&p, &pr), vr + vrd * t, wr + wrd * t, k)
        };
        let (a, b) = (at(h), at(-h));
        let e = tracking_error(&p0, &pr0);
        let ed = error_rate(&e, v, w, vr, wr);
        let rate = velocity_command_rate(&e, &ed, vr, vrd, wrd, k);
        for i in 0..2 {
            let fd = (a[i] - b[i]) / (2.0 * h);
            prop_assert!((fd - rate[i]).abs() < 1e-5 * (1.0 + fd.abs()), "component {}: fd {} analytic {}", i, fd, rate[i]);
        }
    }
}

#[test]
fn v1_is_zero_only_at_zero_error() {
    assert_eq!(lyapunov_v1(&[0.0, 0.0, 0.0], 5.0), 0.0);
    assert!((lyapunov_v1(&[1.0, 2.0, std::f64::consts::PI], 5.0) - (2.5 + 0.4)).abs() < 1e-12);
}

#[test]
fn heading_error_wraps() {
    let e = tracking_error(&[0.0, 0.0, 3.0], &[0.0, 0.0, -3.0]);
    assert!((e[2] - (2.0 * std::f64::consts::PI - 6.0)).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn fused_law_equals_the_separate_functions(
        x in -5.0..5.0f64, y in -5.0..5.0f64, th in -9.0..9.0f64, xr in -5.0..5.0f64, yr in -5.0..5.0f64, thr in -9.0..9.0f64,
        v in -1.0..1.0f64, w in -1.0..1.0f64, vr in 0.0..2.0f64, wr in -1.0..1.0f64, vrd in -1.0..1.0f64, wrd in -1.0..1.0f64,
    ) {
        let k = [10.0, 5.0, 5.0];
        let (p, pr) = ([x, y, th], [xr, yr, thr]);
        let fused = controller::kinematics::kinematic_law(&p, &pr, [v, w], [vr, wr], [vrd, wrd], k);
        let e = tracking_error(&p, &pr);
        let vc = velocity_command(&e, vr, wr, k);
        let ed = error_rate(&e, v, w, vr, wr);
        let vcd = velocity_command_rate(&e, &ed, vr, vrd, wrd, k);
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(a, b)| (a - b).abs() < 1e-9 * (1.0 + b.abs()));
        prop_assert!(close(&fused.e, &e) && close(&fused.v_c, &vc) && close(&fused.e_dot, &ed) && close(&fused.v_c_dot, &vcd));
    }
}
