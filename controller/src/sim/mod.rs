//! Closed-loop simulator (feature `sim`): plant, simulated hardware, scenarios, metrics and plots.
//!
//! The plant integrates a generated model's reduced dynamics with "true" parameters ([`plant`]), with
//! Karnopp stick-slip friction ([`friction`]) and seeded bounded disturbances ([`disturbance`]). The
//! controller only ever sees it through the [`crate::hardware::Hardware`] trait ([`hardware`]).
//!
//! The crate denies `clippy::indexing_slicing` for the embedded controller. The simulator is host code
//! whose loops run over const-generic dimensions that [`Plant::new`] and [`SimHardware::new`] check
//! (NU = NV = NQ - 1, NA = NU - 2), so indexing cannot go out of bounds there; it is allowed here to
//! keep the numerical code readable. Unwraps and panics stay denied.
#![allow(clippy::indexing_slicing)]

pub mod disturbance;
pub mod error;
pub mod fault_metrics;
pub mod faults;
pub mod friction;
pub mod hardware;
pub mod identify;
pub mod injector;
pub mod joint_stops;
pub mod plant;

pub use disturbance::Disturbance;
pub use error::Error;
pub use friction::{Friction, FrictionParams, SlipMode};
pub use hardware::{ActuatorFaults, SensorConfig, SimHardware};
pub use plant::{Plant, PlantState};
pub mod app;
pub mod metrics;
pub mod models;
pub mod output;
pub mod parallel;
pub mod pil;
pub mod plot;
pub mod pose_fix;
pub mod run;
pub mod scenario;
