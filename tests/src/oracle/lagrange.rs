//! Constrained forward dynamics of the full tree by Lagrange multipliers: the reference the reduced model
//! must reproduce.
//!
//! M_f qdd_f + h_f = E tau + K^T lambda and K qdd_f + Kdot qd_f = 0, with K the rolling constraints of both
//! wheels. K has rank 3 (the two lateral rows coincide), so the KKT system uses P K with P the left singular
//! vectors of K's non-zero singular values (an equivalent independent set, held constant at this instant).

use super::Oracle;
use super::christoffel::directional;
use super::constraints::RANK_TOL;
use nalgebra::{DMatrix, DVector};

impl Oracle {
    /// qdd_f (NQ+2) of the full tree under input tau = (tau_R, tau_L, tau_r) and the rolling constraints,
    /// from the KKT system [M_f, (PK)^T; PK, 0] (qdd_f, -lambda) = (E tau - h_f, -P Kdot qd_f), solved by LU.
    /// Returns `None` if the KKT matrix is singular.
    pub fn constrained_acceleration_full(
        &self,
        q_f: &[f64],
        qd_f: &[f64],
        tau: &[f64],
    ) -> Option<DVector<f64>> {
        let n = self.tree.nqf;
        let k = self.rolling_full(q_f);
        // Generic finite differences here (not the yaw shortcut), to stay independent of the reduced model.
        let k_dot = directional(|q| self.rolling_full(q), q_f, qd_f);
        let svd = k.clone().svd(true, false);
        let u = svd.u?;
        let max = svd.singular_values.max();
        let keep: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&i| svd.singular_values[i] > RANK_TOL * max)
            .collect();
        let p = DMatrix::from_fn(keep.len(), k.nrows(), |i, j| u[(j, keep[i])]);
        let (pk, pk_dot) = (&p * &k, &p * k_dot);
        let nc = keep.len();
        let mut kkt = DMatrix::zeros(n + nc, n + nc);
        kkt.view_mut((0, 0), (n, n)).copy_from(&self.mass_full(q_f));
        kkt.view_mut((0, n), (n, nc)).copy_from(&pk.transpose());
        kkt.view_mut((n, 0), (nc, n)).copy_from(&pk);
        let mut rhs = DVector::zeros(n + nc);
        let h = self.bias_full(q_f, qd_f);
        for i in 0..n {
            let input = if i >= 3 { tau[i - 3] } else { 0.0 };
            rhs[i] = input - h[i];
        }
        let constraint_rate = -(pk_dot * DVector::from_column_slice(qd_f));
        rhs.rows_mut(n, nc).copy_from(&constraint_rate);
        let solution = kkt.lu().solve(&rhs)?;
        Some(solution.rows(0, n).into_owned())
    }
}
