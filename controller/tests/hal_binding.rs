//! The embedded-hal binding on the host: fake pins and PWM channels record what the binding drives for
//! forward, reverse, zero duty, the safe state and a failing pin.

use controller::hal::{HBridge, HalHardware, IoError, RobotIo};
use controller::{Commands, Hardware};
use embedded_hal::digital::{self, OutputPin};
use embedded_hal::pwm::{self, SetDutyCycle};
use std::cell::RefCell;
use std::rc::Rc;

/// What the fakes saw, shared between them and the test.
#[derive(Clone, Debug, Default, PartialEq)]
struct Wires {
    duty: [u16; 2],
    dir: [Option<bool>; 2],
    brake: [Option<bool>; 2],
    arm: [f32; 2],
    fail_dir: bool,
}

type Shared = Rc<RefCell<Wires>>;

#[derive(Debug)]
struct FakeError;

impl digital::Error for FakeError {
    fn kind(&self) -> digital::ErrorKind {
        digital::ErrorKind::Other
    }
}

impl pwm::Error for FakeError {
    fn kind(&self) -> pwm::ErrorKind {
        pwm::ErrorKind::Other
    }
}

struct Pwm(Shared, usize);
struct Pin(Shared, usize, bool);

impl pwm::ErrorType for Pwm {
    type Error = FakeError;
}

impl SetDutyCycle for Pwm {
    fn max_duty_cycle(&self) -> u16 {
        1000
    }
    fn set_duty_cycle(&mut self, duty: u16) -> Result<(), FakeError> {
        assert!(duty <= 1000, "duty {duty} above max");
        self.0.borrow_mut().duty[self.1] = duty;
        Ok(())
    }
}

impl digital::ErrorType for Pin {
    type Error = FakeError;
}

impl OutputPin for Pin {
    fn set_low(&mut self) -> Result<(), FakeError> {
        self.set(false)
    }
    fn set_high(&mut self) -> Result<(), FakeError> {
        self.set(true)
    }
}

impl Pin {
    /// The third field says whether this is a direction pin (true) or a brake pin.
    fn set(&mut self, level: bool) -> Result<(), FakeError> {
        let mut w = self.0.borrow_mut();
        if self.2 {
            if w.fail_dir {
                return Err(FakeError);
            }
            w.dir[self.1] = Some(level);
        } else {
            w.brake[self.1] = Some(level);
        }
        Ok(())
    }
}

struct Io(Shared, u32);

impl RobotIo<2> for Io {
    fn now(&mut self) -> f32 {
        self.1 += 1;
        self.1 as f32 * 0.01
    }
    fn wheel_counts(&mut self) -> Result<[i32; 2], IoError> {
        Ok([self.1 as i32, -(self.1 as i32)])
    }
    fn arm_positions(&mut self) -> Result<[f32; 2], IoError> {
        if self.1 == 3 {
            Err(IoError)
        } else {
            Ok([0.1, -0.2])
        }
    }
    fn set_arm_effort(&mut self, effort: &[f32; 2]) -> Result<(), IoError> {
        self.0.borrow_mut().arm = *effort;
        Ok(())
    }
}

type Bridge = HBridge<Pwm, Pin, Pin>;
type Robot = HalHardware<Io, Pwm, Pin, Pin, Pwm, Pin, Pin>;

fn robot() -> (Robot, Shared) {
    let w: Shared = Rc::default();
    let bridge = |i: usize, invert: bool| -> Bridge {
        HBridge {
            pwm: Pwm(w.clone(), i),
            dir: Pin(w.clone(), i, true),
            brake: Pin(w.clone(), i, false),
            invert,
        }
    };
    let hw = HalHardware::new(Io(w.clone(), 0), bridge(0, false), bridge(1, true));
    (hw, w)
}

fn write(hw: &mut impl Hardware<f32, 2>, duty: [f32; 2], arm: [f32; 2]) {
    hw.write(&Commands {
        wheel_duty: duty,
        arm_effort: arm,
    });
}

#[test]
fn starts_safe() {
    let (_hw, w) = robot();
    let w = w.borrow();
    assert_eq!(w.duty, [0, 0]);
    assert_eq!(w.brake, [Some(true), Some(true)]);
}

#[test]
fn forward_reverse_and_zero() {
    let (mut hw, w) = robot();
    // Forward on both wheels: the right bridge's dir goes high, the inverted left one's low.
    write(&mut hw, [0.25, 0.25], [1.5, -2.0]);
    {
        let w = w.borrow();
        assert_eq!(w.duty, [250, 250]);
        assert_eq!(w.dir, [Some(true), Some(false)]);
        assert_eq!(w.brake, [Some(false), Some(false)]);
        assert_eq!(w.arm, [1.5, -2.0]);
    }
    // Reverse; out-of-range duty is clamped to full scale.
    write(&mut hw, [-0.5004, -3.0], [0.0, 0.0]);
    {
        let w = w.borrow();
        assert_eq!(w.duty, [500, 1000]);
        assert_eq!(w.dir, [Some(false), Some(true)]);
        assert_eq!(w.brake, [Some(false), Some(false)]);
    }
    // Zero duty coasts: PWM off, brake released, direction left as it was.
    write(&mut hw, [0.0, 0.0], [0.0, 0.0]);
    let w = w.borrow();
    assert_eq!(w.duty, [0, 0]);
    assert_eq!(w.dir, [Some(false), Some(true)]);
    assert_eq!(w.brake, [Some(false), Some(false)]);
}

#[test]
fn non_finite_duty_and_failing_pin_go_safe() {
    let (mut hw, w) = robot();
    write(&mut hw, [0.5, 0.5], [1.0, 1.0]);
    write(&mut hw, [f32::NAN, 0.5], [1.0, 1.0]);
    assert_eq!(w.borrow().duty[0], 0);
    assert_eq!(w.borrow().brake[0], Some(true));
    assert_eq!(hw.io_errors, 0);
    // A direction pin that fails: both wheels end braked at zero duty and the arm at zero effort.
    w.borrow_mut().fail_dir = true;
    write(&mut hw, [0.7, -0.7], [3.0, 3.0]);
    let s = w.borrow();
    assert_eq!(s.duty, [0, 0]);
    assert_eq!(s.brake, [Some(true), Some(true)]);
    assert_eq!(s.arm, [0.0, 0.0]);
    assert_eq!(hw.io_errors, 1);
}

#[test]
fn a_failed_sensor_read_is_rejected_by_the_controller() {
    use model::paper::{Model, Params};
    let (mut hw, w) = robot();
    let params = Params::<f64>::default().cast::<f32>();
    let mut ctl = controller::Controller::<f32, Model<f32>, 5, 4, 4, 1, 2, 18, 18>::new(
        Model::new(params),
        controller::Config::paper(),
    )
    .expect("paper config is valid");
    let mut faults = Vec::new();
    for _ in 0..5 {
        faults.push(ctl.run_once(&mut hw).fault);
    }
    // The third read fails (NaN arm positions): that period is a fault, not a command from garbage.
    assert_eq!(faults[2], controller::FaultCode::NonFiniteArm);
    assert_eq!(hw.io_errors, 1);
    assert!(w.borrow().duty.iter().all(|d| *d <= 1000));
}
