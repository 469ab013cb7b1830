//! What every part of the emission layer reads: the names of q, nu and tau, and its error.
//!
//! A leaf: it imports nothing from its siblings, so `module`, `items`, `doc`, `summary` and
//! `report` can all depend on it without an import cycle.

use crate::Error;
use crate::derive::Derived;
use crate::expr::{Arena, Id};

/// The name after the `prefix.` of a contract symbol such as `q.theta`.
fn short_name(arena: &Arena, id: Id, prefix: &str) -> String {
    let full = arena.symbol_name(id).unwrap_or("?");
    full.strip_prefix(prefix)
        .and_then(|s| s.strip_prefix('.'))
        .unwrap_or(full)
        .to_owned()
}

/// An emission error of robot `d`, naming the element and the problem.
pub(crate) fn gen_error(d: &Derived, element: &str, problem: String) -> Error {
    Error::Generate {
        path: d.robot.source.clone(),
        element: element.to_owned(),
        problem,
    }
}

/// Names of q, nu and tau as the generated constants list them: NQ, NV and NU entries.
pub(crate) fn names(d: &Derived) -> (Vec<String>, Vec<String>, Vec<String>) {
    let coords =
        d.q.iter()
            .map(|&id| short_name(&d.arena, id, "q"))
            .collect();
    let vels =
        d.nu.iter()
            .map(|&id| short_name(&d.arena, id, "nu"))
            .collect();
    let r = &d.robot;
    let mut inputs = vec![
        r.joints[r.right_wheel].name.clone(),
        r.joints[r.left_wheel].name.clone(),
    ];
    inputs.extend(r.arm_joints.iter().map(|&j| r.joints[j].name.clone()));
    (coords, vels, inputs)
}
