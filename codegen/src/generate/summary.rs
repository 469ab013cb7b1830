//! The readable summary of a derived model and the generated module's documentation.
//!
//! The summary is what a reviewer reads in the `summary_<name>` snapshot: the
//! coordinates, the parameters with their defaults, and for small robots every
//! nonzero entry of M, C, G, A, S, B printed symbolically. Nothing in it depends on
//! timing or on absolute paths, so it is byte-stable across machines.

use super::module::names;
use super::print::{Printer, format_number};
use crate::derive::Derived;
use crate::description::ParamMode;
use crate::expr::{Id, Matrix};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Robots with at most this many coordinates get their entries printed.
pub const SMALL_ROBOT_NQ: usize = 6;

/// Longest entry text printed; longer entries are elided with their length.
pub const MAX_ENTRY_CHARS: usize = 4000;

/// The generated module's documentation, one line per element (without `//! `).
pub fn module_doc(
    d: &Derived,
    coords: &[String],
    vels: &[String],
    inputs: &[String],
) -> Vec<String> {
    let r = &d.robot;
    let g = &d.geometry;
    let list = |v: &[String]| {
        v.iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut l = vec![
        format!("# Robot `{}`", r.name),
        String::new(),
        "Constrained Lagrangian dynamics M(q) qdd + C(q, qd) qd + G(q) = B(q) tau + A(q)^T lambda"
            .to_owned(),
        "with A(q) qd = 0, and with qd = S(q) nu the reduced dynamics".to_owned(),
        "Mbar(q) nudot + Cbar(q, nu) nu + Gbar(q) = Bbar(q) tau, derived and verified symbolically"
            .to_owned(),
        format!(
            "from `model/robots/{}/robot.yaml` (M symmetric positive definite, Mdot - 2C and",
            r.name
        ),
        "d/dt(Mbar) - 2 Cbar skew, A S = 0, B and Bbar of full column rank).".to_owned(),
        String::new(),
        "## Coordinates".to_owned(),
        String::new(),
        format!("- q, NQ = {}: {}.", coords.len(), list(coords)),
        format!("- nu, NV = {}: {}.", vels.len(), list(vels)),
        format!("- tau, NU = {}: {}.", inputs.len(), list(inputs)),
        String::new(),
        "## Parameters".to_owned(),
        String::new(),
    ];
    if d.params.is_empty() {
        l.push("None: this is a numeric model, the description's values are baked in.".to_owned());
    } else {
        l.push("Fields of `Params` and their defaults (`Params::default()`):".to_owned());
        l.push(String::new());
        for p in &d.params {
            l.push(format!(
                "- `{}` = {}: {}",
                p.field,
                format_number(p.default),
                p.doc.trim_end_matches('.')
            ));
        }
    }
    l.extend([
        String::new(),
        "## Conventions".to_owned(),
        String::new(),
        format!("- World frame z up, gravity {} m/s^2 along -z, flat ground.", format_number(r.gravity)),
        format!("- x, y: world position of the origin of the base link `{}`; theta: its yaw.", r.links[r.base_link].name),
        format!(
            "- v: forward speed of the axle midpoint a = ({}, {}) m in the base frame; omega = thetadot.",
            format_number(g.axle_offset[0]),
            format_number(g.axle_offset[1])
        ),
        format!(
            "- Rolling without slip: phidot_R = s_R (v + l omega) / r, phidot_L = s_L (v - l omega) / r with l = {} m, (s_R, s_L) = ({}, {}).",
            format_number(g.axle_half_length),
            format_number(g.wheel_signs[0]),
            format_number(g.wheel_signs[1])
        ),
        "- tau_R, tau_L: wheel torques about each wheel joint's own URDF axis (right first), then the arm joint efforts.".to_owned(),
        "- Every function is generic over `T: RealField + Copy` (f64 and f32), straight-line, allocation-free and `no_std`.".to_owned(),
    ]);
    l
}

/// The text summary of `d`; see the module documentation.
pub fn summarize(d: &Derived) -> String {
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
