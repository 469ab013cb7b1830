//! The paper's neural-network-compensated tracking controller (no_std, no heap).
//!
//! [`Controller`] runs one control period per [`Controller::step`]: odometry and velocity estimates from
//! the encoders ([`odometry`]), the kinematic tracking law of the axle midpoint ([`kinematics`]), the
//! dynamic law taubar = K E + W^T sigma(V^T x) with random-vector functional-link networks ([`nn`]),
//! optionally a nominal computed-torque feedforward from the generated model, the wheel torques through
//! the model's reduced input matrix, the motor model ([`hardware::MotorModel`]), actuator limits, fault
//! detection ([`faults`]) and the Lyapunov monitor ([`monitor`]). Generic over the robot
//! ([`model::Dynamics`]) and the scalar (f32, f64).
//!
//! ```text
//! // Controller<f64, paper::Model<f64>, NQ, NV, NU, NC, NA, NI, NH> with the paper's network sizes:
//! type Ctl = controller::controller_type!(f64, model::paper);
//! let mut ctl = Ctl::new(model, Config::paper())?;
//! // Any other generated robot: Config::for_arm(&robot::ARM_JOINTS).
//! loop { let out = ctl.run_once(&mut robot); /* every 10 ms; out.fault, out.telemetry */ }
//! ```
//!
//! The controller's state is a fixed-size value (no heap): its networks are stored at the capacity
//! its type names, NI inputs and NH hidden units ([`nn`]): 4 848 bytes in f32 for the paper's robot.
//! [`Controller::new_in`] builds it in place, in a static for instance.
//!
//! No heap, no panics (clippy denies indexing, unwrap, expect and panic in this crate), no unsafe; every
//! command is finite and within [`config::Limits`]. The no-std proof is `controller/nostd-check/run.sh`:
//! a `#![no_std] #![no_main]` binary with its own panic handler, built for the host and for
//! thumbv7em-none-eabihf.
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::indexing_slicing,
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic
    )
)]

pub mod config;
mod controller;
mod error;
pub mod faults;
#[cfg(feature = "hal")]
pub mod hal;
pub mod hardware;
pub mod kinematics;
pub mod monitor;
pub mod nn;
pub mod odometry;
pub mod pose_fix;
pub mod reference;
#[cfg(feature = "sim")]
pub mod sim;
pub mod telemetry;

pub use config::{Config, Mode};
pub use controller::Controller;
pub use error::Error;
pub use faults::FaultCode;
pub use hardware::{Commands, Hardware, MotorModel, Sensors};
pub use telemetry::{StepOutput, Telemetry};

/// The [`Controller`] type for the generated robot module `$m` (a path such as `model::paper`, or a
/// module identifier inside `model::dispatch!`) in scalar `$t`: the module's `Model<$t>` and
/// dimensions, and networks sized for the paper's input vectors and the hidden units of
/// [`Config::for_arm`], NI = [`nn::input_capacity`]`(NA)`, NH = [`nn::hidden_units`]`(NA)` (18 and
/// 18 for the paper's robot). A configuration with larger networks needs a `Controller` type with
/// larger NI or NH written out.
#[macro_export]
macro_rules! controller_type {
    ($t:ty, $($m:ident)::+) => {
        $crate::Controller<
            $t,
            $($m)::+::Model<$t>,
            { $($m)::+::NQ },
            { $($m)::+::NV },
            { $($m)::+::NU },
            { $($m)::+::NC },
            { $($m)::+::NA },
            { $crate::nn::input_capacity($($m)::+::NA) },
            { $crate::nn::hidden_units($($m)::+::NA) },
        >
    };
}

/// sin(h) / h, the chord factor of an arc turning by 2h; a Taylor series below |h| = 0.01 (error < 1e-17,
/// and no division by zero), where one control period's turn almost always lies.
pub(crate) fn chord<T: nalgebra::RealField + Copy>(h: T) -> T {
    if h.abs() < lit(0.01) {
        let h2 = h * h;
        T::one() - h2 / lit(6.0) + h2 * h2 / lit(120.0)
    } else {
        sin_cos(h).0 / h
    }
}

/// (sin x, cos x) for the controller's own trigonometry. For f32 the single-precision
/// [`model::trig::sin_cos`]: `RealField`'s f32 functions are libm's `sinf`/`cosf` without std,
/// which compute in f64 and so run as soft-float calls on a single-precision FPU (the Cortex-M4F),
/// and the platform's with std, whose last bits may differ from the target's. Other scalars keep
/// their own `sin_cos` (for f64 with std, the platform's functions).
pub(crate) fn sin_cos<T: nalgebra::RealField + Copy>(x: T) -> (T, T) {
    if (&x as &dyn core::any::Any).is::<f32>() {
        model::trig::sin_cos(x)
    } else {
        x.sin_cos()
    }
}

/// atan2(y, x); for f32 libm's `atan2f` (single precision throughout) on every target, so that the
/// host and the firmware compute the same bits.
pub(crate) fn atan2<T: nalgebra::RealField + Copy>(y: T, x: T) -> T {
    let (ay, ax): (&dyn core::any::Any, &dyn core::any::Any) = (&y, &x);
    if let (Some(&yf), Some(&xf)) = (ay.downcast_ref::<f32>(), ax.downcast_ref::<f32>()) {
        return lit(f64::from(libm::atan2f(yf, xf)));
    }
    y.atan2(x)
}

/// Converts an f64 constant into the scalar type.
pub(crate) fn lit<T: nalgebra::RealField + Copy>(x: f64) -> T {
    nalgebra::convert::<f64, T>(x)
}
