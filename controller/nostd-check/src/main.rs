//! No-std, no-main check binary: instantiates and steps the controller on the paper model with f32.
//!
//! There is no entry point on purpose (that would need `#[no_mangle]`, an unsafe attribute): the
//! `#[used]` static below keeps [`exercise`] and everything it instantiates in the object file, so the
//! whole controller is compiled and linked for the target without std, alloc or unwinding.
#![no_std]
#![no_main]

use controller::{Commands, Config, Controller, Hardware, Sensors};
use model::paper::{Model, Params};

/// Panics cannot unwind without std: stop here.
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    loop {}
}

/// A stand-in device: a counter-driven fake robot, so that `run_once` has something to read and write.
struct FakeRobot {
    k: u32,
    last_duty: [f32; 2],
}

impl Hardware<f32, 2> for FakeRobot {
    fn read(&mut self) -> Sensors<f32, 2> {
        self.k = self.k.wrapping_add(1);
        let t = self.k as f32 * 0.01;
        Sensors {
            time: t,
            wheel_counts: [self.k as i32 * 5, self.k as i32 * 4],
            arm_positions: [0.1 * t, -0.1 * t],
        }
    }
    fn write(&mut self, commands: &Commands<f32, 2>) {
        self.last_duty = commands.wheel_duty;
    }
}

/// Builds a controller on the generated paper model and runs a few periods.
fn exercise() -> f32 {
    let params = Params::<f64>::default().cast::<f32>();
    let Ok(mut ctl) =
        Controller::<f32, Model<f32>, 5, 4, 4, 1, 2, 18, 18>::new(Model::new(params), Config::paper())
    else {
        return -1.0;
    };
    let mut robot = FakeRobot {
        k: 0,
        last_duty: [0.0; 2],
    };
    let mut acc = 0.0;
    for _ in 0..10 {
        let out = ctl.run_once(&mut robot);
        acc += out.telemetry.v4 + robot.last_duty[0];
    }
    acc
}

#[used]
static KEEP: fn() -> f32 = exercise;
