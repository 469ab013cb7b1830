//! The readable summary of a derived model.
//!
//! The summary is what a reviewer reads in the `summary_<name>` snapshot: the
//! coordinates, the parameters with their defaults, what the verifier established, and
//! for small robots every nonzero entry of M, C, G, A, S, B printed symbolically. Nothing
//! in it depends on timing, on absolute paths or on floating-point results, so it is
//! byte-stable across machines.

use super::doc::verification;
use super::print::{Printer, format_number};
use super::shared::names;
use crate::derive::{Derived, VerifyReport};
use crate::description::ParamMode;
use crate::expr::{Id, Matrix};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Robots with at most this many coordinates get their entries printed.
pub const SMALL_ROBOT_NQ: usize = 6;

/// Longest entry text printed; longer entries are elided with their length.
pub const MAX_ENTRY_CHARS: usize = 4000;

/// The text summary of `d`, verified as `report` says; see the module documentation.
pub fn summarize(d: &Derived, report: &VerifyReport) -> String {
    let (coords, vels, inputs) = names(d);
    let r = &d.robot;
    let g = &d.geometry;
    let mut s = String::new();
    let mode = match r.parameters {
        ParamMode::Symbolic => "symbolic",
        ParamMode::Numeric => "numeric",
    };
    let _ = writeln!(s, "robot {}", r.name);
    let _ = writeln!(
        s,
        "parameters: {mode} ({} named), gravity {} m/s^2",
        d.params.len(),
        format_number(r.gravity)
    );
    let _ = writeln!(
        s,
        "coordinates q (NQ = {}): {}",
        coords.len(),
        coords.join(", ")
    );
    let _ = writeln!(
        s,
        "velocities nu (NV = {}): {}",
        vels.len(),
        vels.join(", ")
    );
    let _ = writeln!(
        s,
        "inputs tau (NU = {}): {}",
        inputs.len(),
        inputs.join(", ")
    );
    let mut printer = Printer::new(&d.arena, MAX_ENTRY_CHARS);
    let radius = printer
        .print(g.wheel_radius)
        .unwrap_or_else(|| "?".to_owned());
    let _ = writeln!(
        s,
        "geometry: r = {radius}, l = {}, a = ({}, {}), wheel signs ({}, {})",
        format_number(g.axle_half_length),
        format_number(g.axle_offset[0]),
        format_number(g.axle_offset[1]),
        format_number(g.wheel_signs[0]),
        format_number(g.wheel_signs[1])
    );
    if !d.params.is_empty() {
        s.push_str("\nparameters and defaults:\n");
        for p in &d.params {
            let _ = writeln!(
                s,
                "  p.{} = {}  ({})",
                p.field,
                format_number(p.default),
                p.doc.trim_end_matches('.')
            );
        }
    }
    s.push_str("\nverification:\n");
    for line in verification(report) {
        let _ = writeln!(s, "  {line}");
    }
    if !r.warnings.is_empty() {
        s.push_str("\nwarnings:\n");
        for w in &r.warnings {
            let _ = writeln!(s, "  {w}");
        }
    }
    let small = d.q.len() <= SMALL_ROBOT_NQ;
    if small {
        s.push_str(
            "\nentries below: parameters whose default is 0 (centre-of-mass offsets, products of inertia)\n\
             are set to 0 for readability; the generated code keeps every parameter\n",
        );
    }
    // A private copy of the arena takes the zero substitution without touching the model.
    let mut arena = d.arena.clone();
    let zero = arena.num(0.0);
    let zeros: BTreeMap<Id, Id> = d
        .params
        .iter()
        .filter(|p| p.default == 0.0)
        .map(|p| (p.symbol, zero))
        .collect();
    let mats: [(&str, &Matrix); 6] = [
        ("M", &d.m),
        ("C", &d.c),
        ("G", &d.g),
        ("A", &d.a),
        ("S", &d.s),
        ("B", &d.b),
    ];
    let compact: Vec<(&str, usize, usize, Vec<Id>)> = mats
        .iter()
        .map(|(name, m)| {
            let data = if small {
                arena.substitute(&m.data, &zeros)
            } else {
                m.data.clone()
            };
            (*name, m.rows, m.cols, data)
        })
        .collect();
    let mut printer = Printer::new(&arena, MAX_ENTRY_CHARS);
    for (name, rows, cols, data) in &compact {
        let nonzero: Vec<usize> = (0..data.len())
            .filter(|&k| arena.as_num(data[k]) != Some(0.0))
            .collect();
        let _ = write!(
            s,
            "\n{name} ({rows} x {cols}): {} nonzero entries",
            nonzero.len()
        );
        if !small {
            let _ = writeln!(
                s,
                " (entries printed for robots of at most {SMALL_ROBOT_NQ} coordinates)"
            );
            continue;
        }
        s.push('\n');
        for k in nonzero {
            let (i, j) = (k / cols, k % cols);
            let index = if *cols == 1 {
                format!("{name}[{i}]")
            } else {
                format!("{name}[{i}][{j}]")
            };
            match printer.print(data[k]) {
                Some(text) => {
                    let _ = writeln!(s, "  {index} = {text}");
                }
                None => {
                    let _ = writeln!(s, "  {index} = (longer than {MAX_ENTRY_CHARS} characters)");
                }
            }
        }
    }
    s
}
