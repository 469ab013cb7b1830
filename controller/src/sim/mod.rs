//! Closed-loop simulator (feature `sim`): plant, simulated hardware, scenarios, metrics and plots.
//!
//! The plant integrates a generated model's reduced dynamics with "true" parameters ([`plant`]), with
//! Karnopp stick-slip friction ([`friction`]) and seeded bounded disturbances ([`disturbance`]). The
//! controller only ever sees it through the [`crate::hardware::Hardware`] trait ([`hardware`]).

pub mod disturbance;
pub mod error;
pub mod friction;
pub mod hardware;
pub mod plant;

pub use disturbance::Disturbance;
pub use error::Error;
pub use friction::{Friction, FrictionParams, SlipMode};
pub use hardware::{SensorConfig, SimHardware};
pub use plant::{Plant, PlantState};
pub mod metrics;
pub mod output;
pub mod paper_params;
pub mod plot;
pub mod run;
pub mod scenario;
