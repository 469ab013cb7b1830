//! Cortex-M4F firmware: the paper's controller in f32, one control period per sensor sample.
//!
//! Under QEMU (`cargo xtask pil`) the board is the processor-in-the-loop link of [`board`]: each
//! period the host simulator sends a sensor frame over a semihosting pipe, the firmware runs
//! `Controller::step` on it and answers with the command frame. The instructions of every step are
//! counted with SysTick ([`measure`]), the stack high-water mark by painting. A real board replaces
//! [`board`] with `controller::hal::HalHardware` over its HAL (docs/hardware.md) and calls
//! `Controller::run_once` from its 100 Hz timer.
//!
//! The panic and HardFault handlers put the outputs in the safe state (zero duty, brakes engaged,
//! zero arm effort) before anything else, then report over semihosting and exit with a failure.
#![no_std]
#![no_main]

mod board;
mod measure;

use controller::hardware::wire::{CommandFrame, Control, Status};
use core::mem::MaybeUninit;
use cortex_m_rt::{ExceptionFrame, entry, exception};
use cortex_m_semihosting::{debug, heprintln, hprintln};

/// The robot the firmware is built for: a generated module of the `model` crate, picked by feature.
#[cfg(feature = "paper")]
mod robot {
    #[allow(unused_imports)]
    pub use model::paper::{ARM_JOINTS, Model, NA, NAME, NC, NQ, NU, NV, Params};
}
#[cfg(all(feature = "arm7", not(feature = "paper")))]
mod robot {
    #[allow(unused_imports)]
    pub use model::arm7::{ARM_JOINTS, Model, NA, NAME, NC, NQ, NU, NV, Params};
}
#[cfg(all(feature = "big13", not(any(feature = "paper", feature = "arm7"))))]
mod robot {
    #[allow(unused_imports)]
    pub use model::big13::{ARM_JOINTS, Model, NA, NAME, NC, NQ, NU, NV, Params};
}
use robot::{Model, NA};

/// The configuration and nominal parameters the firmware runs (written by the build script).
mod settings {
    #[allow(unused_imports)]
    use super::robot::{NA, Params};
    include!(concat!(env!("OUT_DIR"), "/config.rs"));
}

/// The controller on the firmware's robot, in f32, its networks sized for the robot's arm
/// (`controller::nn::input_capacity(NA)` inputs, `controller::nn::hidden_units(NA)` hidden units).
type Ctl = controller::controller_type!(f32, robot);

/// Builds the controller in a static (in .bss): `Controller::new_in` assembles the state in the
/// static and draws the networks there, so that the start-up makes no copy of it on the stack, and
/// the state stays out of `main`'s frame. `None` for an invalid configuration (or a second call).
#[inline(never)]
fn build() -> Option<&'static mut Ctl> {
    let slot = cortex_m::singleton!(: MaybeUninit<Ctl> = MaybeUninit::uninit())?;
    Ctl::new_in(slot, Model::new(settings::params()), settings::config()).ok()
}

/// Reports a start-up failure and exits.
fn fail(what: &str) -> ! {
    board::safe_outputs(Status::Panicked);
    heprintln!("wmm-firmware: {}", what);
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}

#[entry]
fn main() -> ! {
    let Some(mut cp) = cortex_m::Peripherals::take() else {
        fail("core peripherals already taken")
    };
    measure::start_timer(&mut cp.SYST);
    let cal_ticks = measure::calibrate();
    measure::paint_stack();
    let Ok(mut link) = board::Link::<NA>::open() else {
        fail("cannot open the semihosting pipes sensors.pipe and commands.pipe")
    };
    let Some(ctl) = build() else {
        fail("the built-in configuration is invalid")
    };
    // The name as bytes: formatting a `str` through `{}` would link core's padding code (6 KB).
    if let Ok(mut out) = cortex_m_semihosting::hio::hstdout() {
        let _ = out.write_all(b"wmm-firmware: robot ");
        let _ = out.write_all(robot::NAME.as_bytes());
    }
    hprintln!(", controller state {} bytes", core::mem::size_of::<Ctl>());
    // The start-up's high-water mark, then a fresh coat for the control loop's. A stack that
    // reached the statics has overwritten them: stop rather than run on corrupted state.
    let startup_stack = measure::stack_used();
    if startup_stack >= measure::stack_capacity() {
        fail("building the controller overflowed the stack into the statics");
    }
    measure::paint_stack();
    loop {
        let Some(frame) = link.receive() else {
            fail("the host closed the sensor pipe or sent a garbled frame")
        };
        match frame.control {
            Control::Step => {
                let t0 = measure::now();
                let out = ctl.step(&frame.sensors);
                let ticks = measure::since(t0);
                link.send(&CommandFrame {
                    status: Status::Commands,
                    a: out.fault as u32,
                    b: ticks,
                    c: 0,
                    commands: out.commands,
                });
            }
            Control::Stop => {
                let mut report = CommandFrame::<NA>::safe(Status::Report);
                report.a = measure::stack_used();
                if report.a >= measure::stack_capacity() {
                    fail("the control loop overflowed the stack into the statics");
                }
                report.b = cal_ticks;
                report.c = startup_stack;
                link.send(&report);
                debug::exit(debug::EXIT_SUCCESS);
            }
            Control::Panic => panic!("deliberate panic requested by the host"),
            Control::Fault => cortex_m::asm::udf(),
        }
    }
}

/// Safe outputs first, then the report: a panic may come from anywhere, including the link.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo<'_>) -> ! {
    board::safe_outputs(Status::Panicked);
    heprintln!("wmm-firmware: panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}

/// A fault (undefined instruction, bus error, escalated usage fault): safe outputs, then the report.
#[exception]
unsafe fn HardFault(ef: &ExceptionFrame) -> ! {
    board::safe_outputs(Status::HardFault);
    heprintln!("wmm-firmware: hard fault at pc {:#010x}", ef.pc());
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}
