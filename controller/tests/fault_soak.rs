//! Soak: many short closed loops with a random fault schedule each: the paper's robot on the
//! experiment-like configuration (100 Hz, quantised encoders, PWM, friction, arm noise, a random
//! plant), and arm7 (a 7-DoF arm on the base, 10 coordinates) and big13 (torso, 7-DoF arm and head,
//! 13) on their default configuration (1 kHz, ideal actuators, both learning controllers) from 7 m
//! off the reference.
//!
//! Invariants of every loop: the run completes (no panic, no plant failure), every command is finite
//! and within its limits (the run's `non_finite_commands` and `out_of_limit_commands` are 0), the
//! network weights stay finite, and after the last fault has ended the controller is back in normal
//! operation (fault code `None`) for the rest of the run (the last 0.3 s on the paper robot, 0.4 s on
//! the others).
//!
//! `cargo test` runs 32 paper, 4 arm7 and 2 big13 schedules; the ignored tests run 10 000, 1 000 and
//! 300 in release, as CI does: `cargo test --release -p controller --features sim --test fault_soak -- --ignored`.
//!
//! The schedules are drawn from a fixed seed ([`SEED`]), so every run of the soak, CI's included, checks
//! the same loops on any machine and a failure reproduces. `PROPTEST_RNG_SEED=<u64>` draws another set
//! (the way to search for new failures); a schedule found that way belongs in `schedules_the_soak_found`
//! (or `numeric_robot_schedules_the_soak_found`).
#![cfg(feature = "sim")]

mod common_robots;

use controller::sim::faults::KINDS;
use controller::sim::scenario::Scenario;
use model::{arm7, big13, paper};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::Path;

/// The seed the schedules are drawn from unless `PROPTEST_RNG_SEED` names another.
const SEED: u64 = 20_261_217;

/// `cases` cases drawn from [`SEED`], or from the environment's seed when one is set.
fn config(cases: u32) -> ProptestConfig {
    let mut config = ProptestConfig::with_cases(cases);
    if config.rng_seed == RngSeed::Random {
        config.rng_seed = RngSeed::Fixed(SEED);
    }
    config
}

/// One random fault: kind index, start, length, wheel, joint, a magnitude in [0, 1].
type FaultDraw = (usize, f64, f64, bool, usize, f64);

/// The scenario's `faults` entries of a schedule. A payload goes on `payload_link`; a robot without
/// symbolic parameters (None) has no payload faults, so they are left out.
fn fault_list(faults: &[FaultDraw], payload_link: Option<&str>) -> String {
    let mut list = String::new();
    for &(k, at, duration, right, joint, x) in faults {
        let (kind, _) = KINDS[k % KINDS.len()];
        if kind == "payload" && payload_link.is_none() {
            continue;
        }
        let link = payload_link.unwrap_or_default();
        let wheel = if right { "right" } else { "left" };
        let extra = match kind {
            "encoder_glitch" => format!(", wheel: {wheel}, counts: {}", 1 + (x * 20000.0) as i64),
            "encoder_frozen" | "motor_dead" => format!(", wheel: {wheel}"),
            "motor_saturated" => format!(", wheel: {wheel}, duty: {x}"),
            "wheel_slip" => format!(", wheel: {wheel}, traction: {}", 0.9 * x),
            "arm_nan" | "arm_inf" | "arm_stuck" => format!(", joint: {joint}"),
            "time_backwards" | "time_forward" => format!(", offset: {}", 0.001 + x),
            "payload" => format!(", link: {link}, mass: {}", 5.0 * x),
            _ => String::new(),
        };
        list.push_str(&format!(
            "  - {{ at: {at}, duration: {duration}, kind: {kind}{extra} }}\n"
        ));
    }
    list
}

/// The scenario text of one paper-robot loop: 3 s of the fig9_experiment configuration.
fn scenario(faults: &[FaultDraw], mass: f64, inertia: f64, a0: f64, seed: u64) -> String {
    let list = fault_list(faults, Some("link2"));
    format!(
        "robot: paper
duration: 3.0
plant_rate: 1000.0
controller_rate: 100.0
log_rate: 100.0
seed: {seed}
runs: [nn]
start: {{ x: 0.0, y: 0.0, theta_deg: 0.0 }}
sensors: {{ encoder_ppr: 600, quadrature: 4, arm_noise_std: 0.001 }}
motor: {{ kind: paper, gear_ratio: 10.0 }}
reference:
  v: {{ bias: 1.1 }}
  omega_deg: {{ bias: -5.7, amp: 28.0, freq: 0.5 }}
params: {{ iyy_wheel_r: 0.001, iyy_wheel_l: 0.001, ixx_wheel_r: 0.0005, ixx_wheel_l: 0.0005, izz_wheel_r: 0.0005, izz_wheel_l: 0.0005 }}
plant: {{ mass_scale: {mass}, inertia_scale: {inertia} }}
friction: {{ a0: {a0}, a1: 0.02, a2: 0.01 }}
controller: {{ k6: 0.1, learning_rate: 10.0 }}
faults:
{list}"
    )
}

/// Runs one paper-robot loop and checks its invariants.
fn check(faults: &[FaultDraw], mass: f64, inertia: f64, a0: f64, seed: u64) -> Result<(), String> {
    let text = scenario(faults, mass, inertia, a0, seed);
    let path = Path::new("<soak>");
    let s = Scenario::parse(&text, path).map_err(|e| format!("{e}\n{text}"))?;
    let runs = controller::sim_run!(paper, &s, path, None, &mut |_, _| {})
        .map_err(|e| format!("run failed: {e}\n{text}"))?;
    invariants(&runs, 2.7, &text)
}

/// Runs one loop of `robot` ("arm7" or "big13", 4 s) and checks its invariants.
fn check_robot(robot: &str, list: &str, start: f64, seed: u64) -> Result<(), String> {
    let text = common_robots::robot_text(robot, 4.0, 100.0, start, seed, list);
    let path = Path::new("<soak>");
    let s = Scenario::parse(&text, path).map_err(|e| format!("{e}\n{text}"))?;
    let runs = match robot {
        "arm7" => controller::sim_run!(arm7, &s, path, None, &mut |_, _| {}),
        "big13" => controller::sim_run!(big13, &s, path, None, &mut |_, _| {}),
        _ => return Err(format!("no soak for robot {robot}")),
    }
    .map_err(|e| format!("run failed: {e}\n{text}"))?;
    invariants(&runs, 3.6, &text)
}

/// The invariants of the module documentation for every run, with normal operation from `tail_from` s.
fn invariants(
    runs: &[controller::sim::run::RunResult],
    tail_from: f64,
    text: &str,
) -> Result<(), String> {
    for r in runs {
        let f = &r.faults;
        if f.non_finite_commands != 0 || f.out_of_limit_commands != 0 {
            return Err(format!(
                "{} non-finite and {} out-of-limit commands\n{text}",
                f.non_finite_commands, f.out_of_limit_commands
            ));
        }
        let m = &r.metrics;
        if !(m.max_weight_norm_vehicle.is_finite() && m.max_weight_norm_arm.is_finite()) {
            return Err(format!("weights not finite\n{text}"));
        }
        let tail: Vec<_> = r.rows.iter().filter(|row| row.t >= tail_from).collect();
        if tail.is_empty() || tail.iter().any(|row| row.fault != 0) {
            let codes: Vec<u8> = tail.iter().map(|row| row.fault).collect();
            return Err(format!(
                "{} not recovered at the end: codes {codes:?}\n{text}",
                r.metrics.controller
            ));
        }
    }
    Ok(())
}

/// A random schedule: one to three faults (on any wheel, or on any of `joints` arm joints) starting
/// in `start`, each at most 0.4 s long. The paper robot's start in [0.5, 1.6] s, so that the last fault
/// ends by 2.0 s and its 3 s run has 0.7 s to recover; arm7's and big13's in [1.0, 2.5] s, ending by
/// 2.9 s, 1.1 s before the end of their 4 s runs.
fn schedule(start: std::ops::Range<f64>, joints: usize) -> impl Strategy<Value = Vec<FaultDraw>> {
    prop::collection::vec(
        (
            0..KINDS.len(),
            start,
            0.0..0.4f64,
            any::<bool>(),
            0..joints,
            0.0..1.0f64,
        ),
        1..=3,
    )
}

proptest! {
    #![proptest_config(config(32))]
    #[test]
    fn random_fault_schedules_keep_the_invariants(
        faults in schedule(0.5..1.6, 2),
        mass in 0.8..1.25f64,
        inertia in 0.8..1.25f64,
        a0 in 0.0..0.4f64,
        seed in 0..1000u64,
    ) {
        check(&faults, mass, inertia, a0, seed).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(config(10_000))]
    #[test]
    #[ignore = "10 000 closed loops: run in release (CI does)"]
    fn ten_thousand_random_fault_schedules_keep_the_invariants(
        faults in schedule(0.5..1.6, 2),
        mass in 0.8..1.25f64,
        inertia in 0.8..1.25f64,
        a0 in 0.0..0.4f64,
        seed in 0..1000u64,
    ) {
        check(&faults, mass, inertia, a0, seed).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(config(4))]
    #[test]
    fn arm7_random_fault_schedules_keep_the_invariants(
        faults in schedule(1.0..2.5, 7),
        seed in 0..1000u64,
    ) {
        check_robot("arm7", &fault_list(&faults, None), -5.0, seed).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(config(1_000))]
    #[test]
    #[ignore = "1 000 closed loops of arm7: run in release (CI does)"]
    fn a_thousand_arm7_fault_schedules_keep_the_invariants(
        faults in schedule(1.0..2.5, 7),
        seed in 0..1000u64,
    ) {
        check_robot("arm7", &fault_list(&faults, None), -5.0, seed).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(config(2))]
    #[test]
    fn big13_random_fault_schedules_keep_the_invariants(
        faults in schedule(1.0..2.5, 10),
        seed in 0..1000u64,
    ) {
        check_robot("big13", &fault_list(&faults, None), -5.0, seed).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(config(300))]
    #[test]
    #[ignore = "300 closed loops of big13: run in release (CI does)"]
    fn three_hundred_big13_fault_schedules_keep_the_invariants(
        faults in schedule(1.0..2.5, 10),
        seed in 0..1000u64,
    ) {
        check_robot("big13", &fault_list(&faults, None), -5.0, seed).map_err(TestCaseError::fail)?;
    }
}

/// Schedules random soaks of arm7 and big13 did not end in normal operation on, kept as
/// regressions. arm7, started on the reference (1 400 schedules, 2026-12-17): after arm sensor faults,
/// or frozen and glitched counters, the law drove the arm's joints far beyond their URDF speed of
/// 2.1 rad/s (Lambda times a large error), the arm's reaction spun the base, and the wheels' speed then
/// exceeded the encoder plausibility bound (`encoder_jump` to the end); the desired joint rate is
/// limited since (docs/design.md). big13, from the start-up transient (2026-12-18): a glitch on the
/// left counter while it was frozen moved the frozen reading by 11 338 counts and back, both within
/// the jump bound; the two steps entered the odometry and the trusted wheel-rate ratio, the predictions
/// for the frozen wheel turned the heading estimate by 1.8 rad, and the computed-torque run never
/// recovered. A frozen counter's first step is not motion since (`estimator.rs`). And a counter
/// frozen through a missed run of 130 periods (an overrun): the stale check compared its last accepted
/// increment, of one 1 ms period, with the limit for the 131 ms period after the overrun, so the frozen
/// wheel read as a wheel at rest and the heading estimate jumped by 0.96 rad; the increment is compared
/// with the limit of its own period since. arm7 from the start-up transient, seed 780 of the
/// 1 000-schedule soak (2026-12-18), computed_torque_nn in `arm_stale` in the last 0.4 s. The first
/// schedule: a clock 0.9 s ahead for 0.3 s during a 0.4 s arm NaN fault; after it the stuck-sensor
/// residual flagged joints pinned at their end stops, and later a joint that the plant's friction had
/// stopped dead from 0.6 rad/s (a joint released from a stick test slid towards the force that would
/// have held it, so its friction pushed it along until it stuck: fixed in `plant.rs`) took the rate
/// check for a stuck sensor. The second (a slip, a glitch and a frozen right counter, the arm whirled by
/// its base at up to 42 rad/s) failed once the plant was fixed. In both the residual predicted the pinned
/// joints from the configuration before the fault and from their filtered rates (Coriolis terms of
/// 660-1 060 rad/s^2 away from the stops); it evaluates the model at the current reading with the
/// frozen joints at rest since, which alone makes both pass. The third (the second with a partial
/// slip), in the nn run: joint 1 hit its end stop at 1.4 rad/s and the impact, through the mass matrix,
/// stopped the wrist from 0.27 rad/s within the period; the rate check took the wrist for a stuck sensor.
/// No repeat is one while some joint is on the limit it was moving towards since. And seed 783's
/// schedule, computed_torque_nn: after a 0.39 s overrun the wrist, come to rest meanwhile, read as
/// moving at its 0.25 rad/s average over the gap, and its next repeated reading as a stuck sensor; after
/// a clock fault the unfiltered rates are unknown since, like after a gap in the arm readings. big13,
/// seed 903 of the 300-schedule soak (2026-12-18), computed_torque_nn in `encoder_jump` to the end: the
/// slip left the odometry 4.5 m and 1.1 rad off, and when the kinematic law's v_c left its limit the
/// feedforward asked the 2000 N m wheels for 1 135 N m (vdot_c of hundreds of m/s^2); the robot reached
/// 13 m/s. The feedforward asks no wheel for more than the ground's grip takes since (`torque.rs`).
/// arm7, seed 786 of the 1 000-schedule soak (2026-12-18), computed_torque_nn in `arm_stale` to the
/// end: the left counter froze while the robot pivoted on its right wheel (0.13 and 20 rad/s), the
/// trusted ratio then predicted the frozen wheel at 975 rad/s, and the filtered wheel speed put Coriolis
/// terms of 66 000 rad/s^2 into the residual of a joint pinned at its end stop. The predictions are held
/// to the jump bound since (`estimator.rs`).
#[test]
fn numeric_robot_schedules_the_soak_found() {
    let cases = [
        (
            "arm7",
            -5.0,
            "  - { at: 2.390164323251502, duration: 0.30048667362486553, kind: time_forward, offset: 0.9009239335580772 }
  - { at: 2.461023666519116, duration: 0.3995429856868407, kind: arm_nan, joint: 0 }
",
            497,
        ),
        (
            "arm7",
            -5.0,
            "  - { at: 1.4421825993596429, duration: 0.2543552297895934, kind: encoder_glitch, wheel: left, counts: 11727 }
  - { at: 2.4435856673270897, duration: 0.34702054289830686, kind: encoder_frozen, wheel: right }
  - { at: 1, duration: 0.3832052572605723, kind: wheel_slip, wheel: right, traction: 0 }
",
            326,
        ),
        (
            "arm7",
            -5.0,
            "  - { at: 1.4421825993596429, duration: 0.2543552297895934, kind: encoder_glitch, wheel: left, counts: 11727 }
  - { at: 2.4435856673270897, duration: 0.34702054289830686, kind: encoder_frozen, wheel: right }
  - { at: 1.3897409049822864, duration: 0.3832052572605723, kind: wheel_slip, wheel: right, traction: 0.30228975804512176 }
",
            435,
        ),
        (
            "arm7",
            -5.0,
            "  - { at: 1.1116871818655447, duration: 0.38845330960941, kind: overrun }
  - { at: 1.5452504011701917, duration: 0.1402845130809227, kind: arm_stuck, joint: 2 }
",
            175,
        ),
        (
            "arm7",
            0.0,
            "  - { at: 1.034692002461966, duration: 0.08961992896277766, kind: arm_stuck, joint: 1 }
  - { at: 2.278830921482994, duration: 0.15595829045337536, kind: arm_nan, joint: 4 }
  - { at: 1.7931227609466998, duration: 0.3525910730911658, kind: arm_inf, joint: 4 }
",
            408,
        ),
        (
            "arm7",
            0.0,
            "  - { at: 1.8390587534338652, duration: 0.3601623442194732, kind: encoder_frozen, wheel: right }
  - { at: 1.3090315529260157, duration: 0.3337854974295795, kind: encoder_glitch, wheel: right, counts: 8757 }
  - { at: 1.5706924800536555, duration: 0.2304974803698816, kind: overrun }
",
            517,
        ),
        (
            "big13",
            -5.0,
            "  - { at: 1.4660739910077698, duration: 0.3718128061989177, kind: arm_nan, joint: 0 }
  - { at: 2.178160608222243, duration: 0.08485813419687716, kind: encoder_glitch, wheel: left, counts: 11338 }
  - { at: 2.115156377145202, duration: 0.25142855426978744, kind: encoder_frozen, wheel: left }
",
            982,
        ),
        (
            "big13",
            -5.0,
            "  - { at: 1.6175188879504223, duration: 0.1297053309773854, kind: overrun }
  - { at: 1, duration: 0.39308558488026013, kind: overrun }
  - { at: 1.6160565319517275, duration: 0.3208381270790186, kind: encoder_frozen, wheel: right }
",
            198,
        ),
        (
            "big13",
            -5.0,
            "  - { at: 2.147770580573417, duration: 0.1261584036768482, kind: encoder_frozen, wheel: left }
  - { at: 1.6750532182052955, duration: 0.3987928200581893, kind: wheel_slip, wheel: right, traction: 0.8042324690079992 }
  - { at: 1.6320828901119757, duration: 0.251470031708383, kind: arm_nan, joint: 5 }
",
            771,
        ),
        (
            "arm7",
            -5.0,
            "  - { at: 1.1777261615701171, duration: 0.3378051131543972, kind: arm_nan, joint: 1 }
  - { at: 1.603103219815206, duration: 0.33258983959936395, kind: encoder_frozen, wheel: left }
  - { at: 2.181689551587116, duration: 0.031140800961230786, kind: arm_stuck, joint: 3 }
",
            383,
        ),
    ];
    for (robot, start, list, seed) in cases {
        if let Err(e) = check_robot(robot, list, start, seed) {
            panic!("{robot}: {e}");
        }
    }
}

/// Schedules the 10 000-case soak once failed on, kept as regressions: the resumption blend rounding a
/// command past its limit, a frozen counter's stale check firing long after the freeze ended, and a
/// wheel that braked to one count a period while the other wheel's counter was frozen: its last accepted
/// increment was still the one from before the freeze, so when the frozen counter moved again the
/// braked wheel was taken for frozen, and the latch held it so through every restart (each time the
/// other wheel broke away first against the 0.3 N m Coulomb friction).
#[test]
fn schedules_the_soak_found() {
    let cases: [(&[FaultDraw], f64, f64, f64, u64); 3] = [
        (
            &[
                (2, 0.5146555673769876, 0.32450720364415914, false, 0, 0.0),
                (7, 0.5, 0.27371181860596216, false, 0, 0.0),
                (4, 1.0001563284259312, 0.1253751850851449, false, 0, 0.0),
            ],
            0.9530492817231367,
            0.9135000884336212,
            0.2972404743949515,
            440,
        ),
        (
            &[
                (2, 1.409880027963191, 0.24091875561483586, false, 0, 0.0),
                (1, 0.9638283517121766, 0.2415501459573981, false, 0, 0.0),
            ],
            1.1198003655576592,
            1.2196534096647096,
            0.34626042709972005,
            87,
        ),
        (
            &[
                (1, 1.3075584415095696, 0.10569671275176501, true, 0, 0.0),
                (
                    5,
                    1.0790057753128433,
                    0.20413976710220486,
                    false,
                    0,
                    0.28514298831359236,
                ),
                (4, 0.5225810160988569, 0.33149092043270767, false, 0, 0.0),
            ],
            0.8947467020400962,
            1.1378376341437375,
            0.2985392133274758,
            105,
        ),
    ];
    for (faults, mass, inertia, a0, seed) in cases {
        if let Err(e) = check(faults, mass, inertia, a0, seed) {
            panic!("{e}");
        }
    }
}

/// The schedule the release soak found (a stuck sensor on the paper arm's joint 1 while it moved, then
/// two frozen wheel counters): without end stops and without the stuck-sensor residual the joint
/// coasted beyond its URDF limit under the safe command and every later sample was
/// `arm_out_of_limits`. It must now end in normal operation like every other schedule.
#[test]
fn the_schedule_that_ended_beyond_a_joint_limit_recovers() {
    let faults: Vec<FaultDraw> = vec![
        (4, 0.7431496002966121, 0.3615781608580233, false, 1, 0.0),
        (1, 1.1694412764081954, 0.3892660324430523, false, 0, 0.0),
        (1, 1.581493000051181, 0.1580367447678914, false, 0, 0.0),
    ];
    check(&faults, 0.8, 0.8, 0.0, 5).unwrap();
}
