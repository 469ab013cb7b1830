//! Projection onto the constraint manifold qd = S(q) nu (paper eq. (13)-(15), corrected).
//!
//! Mbar = S^T M S, Cbar = S^T (M Sdot + C S) with qd = S nu substituted so that Cbar
//! depends on (q, nu), Gbar = S^T G, Bbar = S^T B.

use super::fold::Folded;
use crate::expr::{Arena, Id, Matrix};
use std::collections::BTreeMap;

/// The reduced Mbar (NV x NV), Cbar (NV x NV), Gbar (NV x 1) and Bbar (NV x NU).
#[derive(Clone, Debug)]
pub struct Reduced {
    /// Reduced mass matrix.
    pub mbar: Matrix,
    /// Reduced Coriolis matrix, a function of (q, nu).
    pub cbar: Matrix,
    /// Reduced gravity vector.
    pub gbar: Matrix,
    /// Reduced input matrix.
    pub bbar: Matrix,
}

/// The velocity map qd -> S nu as a substitution (qd symbol -> expression in nu).
pub fn qd_of_nu(a: &mut Arena, s: &Matrix, qd: &[Id], nu: &[Id]) -> BTreeMap<Id, Id> {
    let v = s.mul(a, &Matrix::column(nu.to_vec()));
    qd.iter().copied().zip(v.data).collect()
}

/// Projects the folded model with S; `q_rates` maps each q symbol to its rate in terms of nu.
pub fn reduce(
    a: &mut Arena,
    f: &Folded,
    s: &Matrix,
    q_rates: &BTreeMap<Id, Id>,
    qd_sub: &BTreeMap<Id, Id>,
) -> Reduced {
    let sdot = Matrix {
        rows: s.rows,
        cols: s.cols,
        data: a.time_derivative(&s.data, q_rates),
    };
    let st = s.transpose();
    let stm = st.mul(a, &f.m);
    let mbar = stm.mul(a, s);
    let c_nu = Matrix {
        rows: f.c.rows,
        cols: f.c.cols,
        data: a.substitute(&f.c.data, qd_sub),
    };
    let stc = st.mul(a, &c_nu);
    let c1 = stm.mul(a, &sdot);
    let c2 = stc.mul(a, s);
    let cbar = c1.add(a, &c2);
    let gbar = st.mul(a, &f.g);
    let bbar = st.mul(a, &f.b);
    Reduced {
        mbar,
        cbar,
        gbar,
        bbar,
    }
}
