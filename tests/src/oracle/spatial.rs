//! Spatial (6D) vector algebra in Featherstone's convention: motion vectors are (omega, v), force vectors (n, f).
//!
//! Everything here is textbook (R. Featherstone, "Rigid Body Dynamics Algorithms", 2008, ch. 2) and
//! deliberately written with explicit 6x6 matrices: clarity over speed, since this is a test oracle.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// The cross-product matrix: `skew(a) b = a x b` (3x3).
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rotation matrix of angle `angle` about the unit vector `axis` (Rodrigues' formula):
/// R = I + sin(angle) \[k\]x + (1 - cos(angle)) \[k\]x^2 (3x3), columns are the rotated frame's axes.
pub fn rotation(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = skew(axis);
    Matrix3::identity() + k * angle.sin() + k * k * (1.0 - angle.cos())
}

/// Plücker transform of motion vectors from frame A to frame B (6x6):
/// BX_A = \[E, 0; -E \[p\]x, E\], where `e` = E maps A coordinates to B coordinates (E = R^T when the columns of R
/// are B's axes in A) and `p` is B's origin in A coordinates.
pub fn plucker(e: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix6<f64> {
    let mut x = Matrix6::zeros();
    let lower = -e * skew(p);
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(e);
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(e);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&lower);
    x
}

/// Motion cross product matrix: `crm(v) m = v x m` for motion vectors (6x6):
/// crm((w, v)) = \[\[w\]x, 0; \[v\]x, \[w\]x\].
pub fn crm(v: &Vector6<f64>) -> Matrix6<f64> {
    let w = skew(&v.fixed_rows::<3>(0).into_owned());
    let u = skew(&v.fixed_rows::<3>(3).into_owned());
    let mut x = Matrix6::zeros();
    x.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    x.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    x.fixed_view_mut::<3, 3>(3, 0).copy_from(&u);
    x
}

/// Force cross product matrix: `crf(v) f = v x* f = -crm(v)^T f` (6x6).
pub fn crf(v: &Vector6<f64>) -> Matrix6<f64> {
    -crm(v).transpose()
}

/// Spatial inertia of a body about its frame origin, from mass `m`, centre of mass `c` and the rotational
/// inertia `ic` about the centre of mass (all in the body frame), 6x6:
/// I = \[Ic + m \[c\]x \[c\]x^T, m \[c\]x; m \[c\]x^T, m 1\].
pub fn spatial_inertia(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Matrix6<f64> {
    let cx = skew(c);
    let mut i = Matrix6::zeros();
    let top_left = ic + cx * cx.transpose() * m;
    i.fixed_view_mut::<3, 3>(0, 0).copy_from(&top_left);
    i.fixed_view_mut::<3, 3>(0, 3).copy_from(&(cx * m));
    i.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(cx.transpose() * m));
    i.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    i
}

#[cfg(test)]
mod unit {
    use super::*;

    /// A transform followed by its inverse construction must give the identity, and the force transform
    /// (X^-T) must preserve the power pairing f . m.
    #[test]
    fn plucker_preserves_power() {
        let axis = Vector3::new(0.3, -0.4, 0.5).normalize();
        let r = rotation(&axis, 0.7);
        let p = Vector3::new(0.1, -0.2, 0.3);
        let x = plucker(&r.transpose(), &p);
        let m = Vector6::new(0.1, 0.2, 0.3, -0.4, 0.5, -0.6);
        let f = Vector6::new(-0.3, 0.2, 0.7, 0.4, -0.1, 0.9);
        let f_b = x.try_inverse().expect("invertible").transpose() * f;
        assert!((f_b.dot(&(x * m)) - f.dot(&m)).abs() < 1e-14);
        // Rotation about the axis leaves the axis fixed and is orthonormal.
        assert!((r * axis - axis).norm() < 1e-15);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-15);
    }

    /// The kinetic energy from the spatial inertia equals the textbook 1/2 m |v_c|^2 + 1/2 w^T Ic w.
    #[test]
    fn spatial_inertia_energy() {
        let c = Vector3::new(0.2, -0.1, 0.05);
        let ic = Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.4, -0.03, 0.02, -0.03, 0.5);
        let m = 2.5;
        let w = Vector3::new(0.3, -1.2, 0.8);
        let v = Vector3::new(1.0, 0.5, -0.2);
        let big_v = Vector6::new(w.x, w.y, w.z, v.x, v.y, v.z);
        let vc = v + w.cross(&c);
        let expect = 0.5 * m * vc.norm_squared() + 0.5 * w.dot(&(ic * w));
        let got = 0.5 * big_v.dot(&(spatial_inertia(m, &c, &ic) * big_v));
        assert!((got - expect).abs() < 1e-14);
    }
}
