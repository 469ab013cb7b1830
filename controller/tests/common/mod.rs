//! Test fixtures: a closed-form mobile manipulator model and a small plant simulator.
#![allow(dead_code)]

pub mod fixture;
pub mod plant;
