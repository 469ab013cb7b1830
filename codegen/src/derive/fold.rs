//! Folding the wheel spin angles out of the full tree through qd_f = T(q) qd.
//!
//! M = T^T M_f T, C = T^T C_f T + T^T M_f Tdot, G = T^T G_f and B = T^T E, where E
//! selects (phi_R, phi_L, q_r) in q_f. This C (not the Christoffel symbols of the folded
//! M) keeps Mdot - 2C = T^T (Mdot_f - 2C_f) T + (X - X^T), X = Tdot^T M_f T, skew.

use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

/// The folded M (NQ x NQ), C (NQ x NQ), G (NQ x 1) and B (NQ x NU).
#[derive(Clone, Debug)]
pub struct Folded {
    /// Mass matrix.
    pub m: Matrix,
    /// Coriolis matrix, a function of (q, qd).
    pub c: Matrix,
    /// Gravity vector.
    pub g: Matrix,
    /// Input matrix.
    pub b: Matrix,
}

/// Folds (M_f, C_f, G_f) with T; `rates` maps each q symbol T depends on to its qd symbol.
pub fn fold(
    a: &mut Arena,
    mf: &Matrix,
    cf: &Matrix,
    gf: &Matrix,
    t: &Matrix,
    rates: &BTreeMap<Id, Id>,
) -> Folded {
    let (nf, nq) = (t.rows, t.cols);
    let tdot = Matrix {
        rows: nf,
        cols: nq,
        data: a.time_derivative(&t.data, rates),
    };
    let tt = t.transpose();
    let ttm = tt.mul(a, mf);
    let m = ttm.mul(a, t);
    let ttc = tt.mul(a, cf);
    let c1 = ttc.mul(a, t);
    let c2 = ttm.mul(a, &tdot);
    let c = c1.add(a, &c2);
    let g = tt.mul(a, gf);
    // E (NF x NU) picks phi_R, phi_L and q_r, i.e. every row of q_f but x, y, theta.
    let mut e = Matrix::zeros(a, nf, nf - 3);
    let one = a.num(1.0);
    for k in 0..nf - 3 {
        e.set(3 + k, k, one);
    }
    let b = tt.mul(a, &e);
    Folded { m, c, g, b }
}
