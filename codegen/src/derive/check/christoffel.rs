//! The Christoffel-consistent Coriolis matrix C_f of the full tree.
//!
//! C_f\[i\]\[j\] = 1/2 sum_k (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k, which makes
//! Mdot_f - 2 C_f skew. The partial derivatives dM_f/dq_k are computed once per
//! coordinate with `diff_many` (shared memo) and reused for all three terms.

use crate::expr::{Arena, Id, Matrix};

/// C_f (NF x NF) from M_f, the coordinates `dep` = (q_f index, symbol) that M_f may
/// depend on, and the velocity expressions `qd_f` (NF).
pub fn coriolis(a: &mut Arena, mf: &Matrix, dep: &[(usize, Id)], qd_f: &[Id]) -> Matrix {
    let nf = mf.rows;
    let mut d: Vec<Option<Matrix>> = vec![None; nf];
    for &(k, x) in dep {
        let data = a.diff_many(&mf.data, x);
        d[k] = Some(Matrix {
            rows: nf,
            cols: nf,
            data,
        });
    }
    let half = a.num(0.5);
    let mut c = Matrix::zeros(a, nf, nf);
    let mut terms = Vec::new();
    for i in 0..nf {
        for j in 0..nf {
            terms.clear();
            for k in 0..nf {
                let mut parts = Vec::with_capacity(3);
                if let Some(dk) = &d[k] {
                    parts.push(dk.get(i, j));
                }
                if let Some(dj) = &d[j] {
                    parts.push(dj.get(i, k));
                }
                if let Some(di) = &d[i] {
                    let e = a.neg(di.get(j, k));
                    parts.push(e);
                }
                let gamma = a.add(&parts);
                if a.as_num(gamma) == Some(0.0) {
                    continue;
                }
                terms.push(a.mul(&[gamma, qd_f[k]]));
            }
            let sum = a.add(&terms);
            let v = a.mul(&[half, sum]);
            c.set(i, j, v);
        }
    }
    c
}
