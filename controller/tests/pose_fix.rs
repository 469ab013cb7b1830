//! Pose-fix fusion against closed forms: a delayed fix is compared with the estimate of its own
//! instant, the correction is the gain times the innovation carried rigidly to the present, an isolated
//! outlier is dropped, a run of agreeing outliers is fused, and a fix older than the history is dropped.

use controller::config::{Config, EstimatorConfig};
use controller::pose_fix::{FixOutcome, HISTORY, PoseFix, PoseHistory};

fn cfg() -> EstimatorConfig<f64> {
    Config::<f64, 2>::paper().estimator
}

/// A history of a straight drive along x at 1 m/s sampled every 10 ms for 0.5 s (stride 2), and the
/// current pose at its end.
fn straight() -> (PoseHistory<f64>, [f64; 3]) {
    let mut h = PoseHistory::new(2);
    let mut pose = [0.0; 3];
    for k in 0..=50 {
        let t = 0.01 * f64::from(k);
        pose = [t, 0.0, 0.0];
        h.record(t, pose);
    }
    (h, pose)
}

#[test]
fn a_delayed_fix_moves_the_estimate_by_the_gain_times_the_innovation() {
    let (mut h, mut pose) = straight();
    let c = cfg();
    // Measured at t = 0.45 s (0.05 s ago) 5 cm to the left of the estimate of that instant, which was
    // (0.45, 0, 0): the present estimate moves by k * 5 cm to the left, not by what the 0.05 s of
    // motion since would make of a fix compared with the present.
    let fix = PoseFix {
        time: 0.45,
        pose: [0.45, 0.05, 0.0],
    };
    assert_eq!(h.fuse(&fix, &mut pose, &c), FixOutcome::Fused);
    let k = c.pose_fix_gain;
    assert!((pose[0] - 0.5).abs() < 1e-12, "{pose:?}");
    assert!((pose[1] - k * 0.05).abs() < 1e-12, "{pose:?}");
    assert_eq!(h.counts().fused, 1);
}

#[test]
fn a_heading_correction_rotates_the_motion_since_the_fix() {
    let (mut h, mut pose) = straight();
    let c = cfg();
    // The fix at t = 0.3 s says the heading was 0.05 rad: the 0.2 m driven since turns with it.
    let fix = PoseFix {
        time: 0.3,
        pose: [0.3, 0.0, 0.05],
    };
    assert_eq!(h.fuse(&fix, &mut pose, &c), FixOutcome::Fused);
    let rot = c.pose_fix_heading_gain * 0.05;
    let want = [0.3 + 0.2 * rot.cos(), 0.2 * rot.sin(), rot];
    for (a, b) in pose.iter().zip(want) {
        assert!((a - b).abs() < 1e-12, "{pose:?} against {want:?}");
    }
}

#[test]
fn an_isolated_outlier_is_dropped_and_agreeing_outliers_are_fused() {
    let c = cfg();
    let (mut h, mut pose) = straight();
    let wild = PoseFix {
        time: 0.5,
        pose: [1.5, 0.0, 0.0],
    };
    assert_eq!(h.fuse(&wild, &mut pose, &c), FixOutcome::Outlier);
    assert_eq!(pose, [0.5, 0.0, 0.0]);
    // A good fix after it is fused and resets the outlier count.
    let good = PoseFix {
        time: 0.5,
        pose: [0.5, 0.01, 0.0],
    };
    assert_eq!(h.fuse(&good, &mut pose, &c), FixOutcome::Fused);
    // The estimate is 0.5 m off (a slip): pose_fix_confirm fixes in a row that agree with each other
    // are taken to be right; the first ones are outliers, then they are fused.
    let mut outcomes = Vec::new();
    for _ in 0..c.pose_fix_confirm + 3 {
        let off = PoseFix {
            time: 0.5,
            pose: [pose[0] + 0.5, pose[1], pose[2]],
        };
        outcomes.push(h.fuse(&off, &mut pose, &c));
    }
    let n = c.pose_fix_confirm as usize;
    assert!(
        outcomes[..n - 1].iter().all(|o| *o == FixOutcome::Outlier),
        "{outcomes:?}"
    );
    assert!(
        outcomes[n - 1..].iter().all(|o| *o == FixOutcome::Fused),
        "{outcomes:?}"
    );
}

#[test]
fn a_fix_older_than_the_history_or_not_finite_is_dropped() {
    let c = cfg();
    let (mut h, mut pose) = straight();
    // Stride 2 over 10 ms samples: the history spans (HISTORY - 1) * 20 ms before the newest sample.
    let oldest = 0.5 - (HISTORY as f64 - 1.0) * 0.02;
    let old = PoseFix {
        time: oldest - 0.011,
        pose: [0.0; 3],
    };
    assert_eq!(h.fuse(&old, &mut pose, &c), FixOutcome::TooOld);
    let nan = PoseFix {
        time: 0.5,
        pose: [f64::NAN, 0.0, 0.0],
    };
    assert_eq!(h.fuse(&nan, &mut pose, &c), FixOutcome::NotFinite);
    assert_eq!(pose, [0.5, 0.0, 0.0]);
    // A clock that goes backwards clears the history: nothing older than the new stamp is placed.
    h.record(0.1, pose);
    let before = PoseFix {
        time: 0.05,
        pose: [0.5, 0.0, 0.0],
    };
    assert_eq!(h.fuse(&before, &mut pose, &c), FixOutcome::TooOld);
}

#[test]
fn the_stride_makes_the_history_span_the_latency() {
    // 0.3 s at 1 kHz over HISTORY - 2 intervals: 22 samples per entry; at 100 Hz, 3.
    assert_eq!(PoseHistory::<f64>::stride_for(0.3, 0.001), 22);
    assert_eq!(PoseHistory::<f64>::stride_for(0.3, 0.01), 3);
    assert_eq!(PoseHistory::<f64>::stride_for(0.0, 0.01), 1);
}
