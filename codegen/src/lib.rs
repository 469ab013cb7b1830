//! Symbolic derivation of constrained wheeled-mobile-manipulator dynamics and Rust emission.
//!
//! Data flows one way: a robot description ([`description`]) is derived into a
//! symbolic model with the expression engine ([`expr`]), verified, and emitted
//! as fixed-size, allocation-free Rust.

pub mod derive;
pub mod description;
mod error;
pub mod expr;
pub mod generate;

pub use error::Error;
