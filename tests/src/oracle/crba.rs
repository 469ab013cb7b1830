//! Mass matrix of the full tree, twice: the composite-rigid-body algorithm and the Jacobian route.
//!
//! The two are independent algorithms (spatial recursion versus world-frame geometric Jacobians) so that
//! each cross-checks the other.

use super::kinematics::Tree;
use super::rnea::Workspace;
use nalgebra::{DMatrix, Vector6};

/// Composite-rigid-body algorithm (Featherstone 2008, table 6.2): writes M_f(q) ((NQ+2) x (NQ+2)) into `m`.
///
/// I^c_i = I_i + sum over children of jX_i^T I^c_j jX_i; M_ii = S_i^T I^c_i S_i, and walking F = I^c_i S_i
/// up the tree (F = jX_p^T F) gives M_ij = M_ji = F^T S_j for every ancestor j of i.
pub fn crba_into(tree: &Tree, q: &[f64], ws: &mut Workspace, m: &mut DMatrix<f64>) {
    for (b, body) in tree.bodies.iter().enumerate() {
        ws.x[b] = tree.parent_transform(b, q);
        ws.ic[b] = body.spatial;
    }
    for b in (0..tree.bodies.len()).rev() {
        if let Some(p) = tree.bodies[b].parent {
            let composite = ws.x[b].transpose() * ws.ic[b] * ws.x[b];
            ws.ic[p] += composite;
        }
    }
    m.fill(0.0);
    for (i, body) in tree.bodies.iter().enumerate() {
        let Some(ci) = body.coord else { continue };
        let mut f: Vector6<f64> = ws.ic[i] * tree.subspace(i);
        m[(ci, ci)] = tree.subspace(i).dot(&f);
        let mut j = i;
        while let Some(p) = tree.bodies[j].parent {
            f = ws.x[j].transpose() * f;
            j = p;
            if let Some(cj) = tree.bodies[j].coord {
                let value = f.dot(&tree.subspace(j));
                m[(ci, cj)] = value;
                m[(cj, ci)] = value;
            }
        }
    }
}

/// Mass matrix by the Jacobian route: M_f = sum_b m_b J_vb^T J_vb + J_wb^T (R_b Ic_b R_b^T) J_wb,
/// J_vb the linear Jacobian of body b's centre of mass and J_wb its angular Jacobian (world frame).
pub fn mass_by_jacobians(tree: &Tree, q: &[f64]) -> DMatrix<f64> {
    let poses = tree.poses(q);
    let mut m = DMatrix::zeros(tree.nqf, tree.nqf);
    for (b, body) in tree.bodies.iter().enumerate() {
        let com_world = poses[b].origin + poses[b].rotation * body.com;
        let (jv, jw) = tree.point_jacobian(&poses, b, &com_world);
        let inertia_world = poses[b].rotation * body.inertia * poses[b].rotation.transpose();
        let inertia_world = nalgebra::DMatrix::from_column_slice(3, 3, inertia_world.as_slice());
        m += jv.transpose() * &jv * body.mass + jw.transpose() * inertia_world * &jw;
    }
    m
}
