//! M_f and G_f by the composite-rigid-body recursion in joint frames (Featherstone's CRBA).
//!
//! Every link L gets a frame F(L) at its origin whose z axis is the axis of the joint that moves
//! it: F(L) = link frame rotated by a constant Q_L with Q_L e_z = axis (the base's frame is its
//! link frame, z being theta's axis; [`super::frames`] picks the Q_L). Joint i from parent P to
//! child C then maps F(C) into F(P) by x_P = E x_C + r with E = K Rz(q_i + delta_i) (K constant,
//! a twist about x or a signed permutation where the frames allow, delta_i a constant offset) and
//! r = Q_P^T p_o (plus K e_z q_i for a prismatic joint), and its motion subspace in F(C) is
//! S = (e_z; 0) (revolute) or (0; e_z) (prismatic). A spatial inertia about a frame's origin is
//! (m, h = m c, Ibar).
//!
//! - Backward pass: I^C_C = I_C + sum over child joints of X^T I^C X, with h' = E h + m r and
//!   Ibar' = E Ibar E^T + 2 (r . E h) 1 - (E h r^T + r (E h)^T) + m (|r|^2 1 - r r^T).
//! - Columns: F_i = I^C_i S_i, so M_f\[i\]\[i\] = Ibar^C_zz (revolute) or m^C (prismatic); F moves up
//!   as a force, n' = E n + r x (E f), f' = E f, and M_f\[j\]\[i\] = S_j . F in F(C_j) for each
//!   ancestor j. In the base frame theta takes n_z and the world (x, y) rows R_2(theta) (f_x, f_y);
//!   M_f\[x\]\[x\] = M_f\[y\]\[y\] = total mass.
//! - Gravity from the same composites: with g_C = E^T g_P the gravity vector in F(C) (g in the base
//!   frame is (0, 0, -g0): the base only yaws), G_f\[i\] = -g_C . (e_z x h^C) = g_x h_y - g_y h_x
//!   (revolute) and -m^C g_z (prismatic); G_f is 0 for x, y and theta.
//!
//! The bodies are regrouped first (`regroup`): what a revolute joint cannot move is carried by
//! its parent, which leaves M_f, C_f and G_f unchanged and every recursion shorter.
//!
//! Everything an entry needs is built once per joint (composites, forces, gravity directions) and
//! shared through the arena, so M_f costs O(n) inertia transforms plus one force transform per
//! (ancestor, joint) pair, and rotations about z cost 4 products per vector. The Lagrangian route
//! ([`check::lagrange`](super::check::lagrange), base frame, per-body Jacobians) is kept as an independent cross-check.

use super::frames::joint_frames;
use super::kinematics::{ARM0, V3, joint_coords, yaw_rotate};
use super::params::ParamSet;
use crate::Error;
use crate::description::{JointKind, Robot};
use crate::expr::{Arena, Id, Matrix};
use nalgebra::Matrix3;

/// Index of the symmetric 3 x 3 entry (r, s) in the order xx, yy, zz, xy, xz, yz.
fn sym(r: usize, s: usize) -> usize {
    match (r.min(s), r.max(s)) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) => 3,
        (0, 2) => 4,
        _ => 5,
    }
}

/// `x - y` with sums kept whole (see [`Arena::add_grouped`]).
pub(super) fn gsub(a: &mut Arena, x: Id, y: Id) -> Id {
    let ny = a.neg(y);
    a.add_grouped(&[x, ny])
}

/// A spatial inertia about a frame's origin in that frame's axes.
#[derive(Clone, Copy, Debug)]
pub(super) struct Inertia {
    pub(super) m: Id,
    pub(super) h: V3,
    /// Ibar as xx, yy, zz, xy, xz, yz.
    pub(super) i: [Id; 6],
}

/// A spatial vector (angular; linear) of expressions: a motion or a force.
pub(super) type Spatial = (V3, V3);

/// A rotation about z by an angle with cosine c and sine s, and the double angle's (c2, s2).
#[derive(Clone, Copy, Debug)]
struct ZRot {
    c: Id,
    s: Id,
    c2: Id,
    s2: Id,
}

impl ZRot {
    /// Rz(q + offset), the offset given by its cosine and sine.
    fn new(a: &mut Arena, q: Id, offset: Option<(f64, f64)>) -> Self {
        let (mut c, mut s) = (a.cos(q), a.sin(q));
        if let Some((co, so)) = offset {
            // cos(q + d) = c cos d - s sin d, sin(q + d) = s cos d + c sin d.
            let (co, so) = (a.num(co), a.num(so));
            let (cc, ss) = (a.mul(&[c, co]), a.mul(&[s, so]));
            let (sc, cs) = (a.mul(&[s, co]), a.mul(&[c, so]));
            (c, s) = (gsub(a, cc, ss), a.add_grouped(&[sc, cs]));
        }
        let (cc, ss) = (a.mul(&[c, c]), a.mul(&[s, s]));
        let c2 = gsub(a, cc, ss);
        let two = a.num(2.0);
        let s2 = a.mul(&[two, c, s]);
        ZRot { c, s, c2, s2 }
    }

    /// Rz v = (c v_x - s v_y, s v_x + c v_y, v_z).
    fn apply(&self, a: &mut Arena, v: &V3) -> V3 {
        self.turn(a, v, false)
    }

    /// Rz^T v = (c v_x + s v_y, -s v_x + c v_y, v_z).
    fn apply_t(&self, a: &mut Arena, v: &V3) -> V3 {
        self.turn(a, v, true)
    }

    /// Rz v, or Rz^T v when `inverse` (the sine terms change sign).
    fn turn(&self, a: &mut Arena, v: &V3, inverse: bool) -> V3 {
        let (cx, sy, sx, cy) = (
            a.mul(&[self.c, v[0]]),
            a.mul(&[self.s, v[1]]),
            a.mul(&[self.s, v[0]]),
            a.mul(&[self.c, v[1]]),
        );
        if inverse {
            [a.add_grouped(&[cx, sy]), gsub(a, cy, sx), v[2]]
        } else {
            [gsub(a, cx, sy), a.add_grouped(&[sx, cy]), v[2]]
        }
    }

    /// Rz Ibar Rz^T through the double angle: with A = (xx + yy) / 2, B = (xx - yy) / 2 and
    /// D = B c2 - xy s2, xx' = A + D, yy' = A - D, xy' = B s2 + xy c2; (xz, yz) rotate as a vector.
    fn inertia(&self, a: &mut Arena, x: &Inertia) -> Inertia {
        let [xx, yy, zz, xy, xz, yz] = x.i;
        let half = a.num(0.5);
        let sum = a.add_grouped(&[xx, yy]);
        let diff = gsub(a, xx, yy);
        let (am, bm) = (a.mul(&[half, sum]), a.mul(&[half, diff]));
        let (bc, xys) = (a.mul(&[bm, self.c2]), a.mul(&[xy, self.s2]));
        let d = gsub(a, bc, xys);
        let (bs, xyc) = (a.mul(&[bm, self.s2]), a.mul(&[xy, self.c2]));
        let v = self.apply(a, &[xz, yz, zz]);
        Inertia {
            m: x.m,
            h: self.apply(a, &x.h),
            i: [
                a.add_grouped(&[am, d]),
                gsub(a, am, d),
                zz,
                a.add_grouped(&[bs, xyc]),
                v[0],
                v[1],
            ],
        }
    }
}

/// `k v` for a numeric 3 x 3 matrix, skipping zero coefficients.
fn const_mul(a: &mut Arena, k: &Matrix3<f64>, v: &V3) -> V3 {
    [0, 1, 2].map(|r| {
        let terms: Vec<Id> = (0..3)
            .filter(|&c| k[(r, c)] != 0.0)
            .map(|c| {
                let kc = a.num(k[(r, c)]);
                a.mul(&[kc, v[c]])
            })
            .collect();
        a.add_grouped(&terms)
    })
}

/// `k Ibar k^T` and `k h` for a numeric rotation k (signed permutations cost nothing).
fn const_rotate(a: &mut Arena, k: &Matrix3<f64>, x: &Inertia) -> Inertia {
    let mut i = [x.m; 6];
    for (r, s) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
        let mut terms = Vec::new();
        for u in 0..3 {
            for w in u..3 {
                // Ibar is symmetric: (u, w) and (w, u) share one entry.
                let coef = if u == w {
                    k[(r, u)] * k[(s, u)]
                } else {
                    k[(r, u)] * k[(s, w)] + k[(r, w)] * k[(s, u)]
                };
                if coef != 0.0 {
                    let kc = a.num(coef);
                    terms.push(a.mul(&[kc, x.i[sym(u, w)]]));
                }
            }
        }
        i[sym(r, s)] = a.add_grouped(&terms);
    }
    Inertia {
        m: x.m,
        h: const_mul(a, k, &x.h),
        i,
    }
}

/// The inertia moved to a frame whose origin sits at -r in the current one (x' = x + r):
/// h' = h + m r, Ibar' = Ibar + 2 (r . h) 1 - (h r^T + r h^T) + m (|r|^2 1 - r r^T).
fn shift(a: &mut Arena, r: &V3, x: &Inertia) -> Inertia {
    let is_zero = |a: &Arena, v: Id| a.as_num(v) == Some(0.0);
    if r.iter().all(|&v| is_zero(a, v)) {
        return *x;
    }
    let h: V3 = [0, 1, 2].map(|k| {
        let mr = a.mul(&[x.m, r[k]]);
        a.add_grouped(&[x.h[k], mr])
    });
    let mut i = x.i;
    let (two, m1) = (a.num(2.0), a.num(-1.0));
    for (p, q) in [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
        let mut terms = vec![x.i[sym(p, q)]];
        if p == q {
            for k in (0..3).filter(|&k| k != p) {
                terms.push(a.mul(&[two, r[k], x.h[k]]));
                terms.push(a.mul(&[x.m, r[k], r[k]]));
            }
        } else {
            terms.push(a.mul(&[m1, x.h[p], r[q]]));
            terms.push(a.mul(&[m1, r[p], x.h[q]]));
            terms.push(a.mul(&[m1, x.m, r[p], r[q]]));
        }
        i[sym(p, q)] = a.add_grouped(&terms);
    }
    Inertia { m: x.m, h, i }
}

/// How joint i maps its child's frame into its parent's: x_P = K Rz(q + delta) x_C + r.
pub(super) struct Link {
    pub(super) parent: usize,
    pub(super) child: usize,
    pub(super) coord: usize,
    pub(super) revolute: bool,
    /// Rz(q_i + delta_i) for a revolute arm joint; None when the rotation is fixed (wheels at
    /// phi = 0, prismatic joints).
    rot: Option<ZRot>,
    k: Matrix3<f64>,
    r: V3,
}

impl Link {
    /// The joint's motion subspace in the child's frame: (e_z; 0) or (0; e_z).
    pub(super) fn subspace(&self, a: &mut Arena) -> Spatial {
        z_motion(a, self.revolute)
    }

    /// S . F for a force F in the child's frame: its angular or linear z component.
    pub(super) fn along(&self, f: &Spatial) -> Id {
        if self.revolute { f.0[2] } else { f.1[2] }
    }

    /// A force in the child's frame expressed in the parent's: n' = E n + r x (E f), f' = E f.
    pub(super) fn force_up(&self, a: &mut Arena, (n, f): &Spatial) -> Spatial {
        let (mut n, mut f) = (*n, *f);
        if let Some(z) = &self.rot {
            n = z.apply(a, &n);
            f = z.apply(a, &f);
        }
        f = const_mul(a, &self.k, &f);
        n = const_mul(a, &self.k, &n);
        let rf = cross(a, &self.r, &f);
        n = [0, 1, 2].map(|k| a.add_grouped(&[n[k], rf[k]]));
        (n, f)
    }

    /// A motion in the parent's frame expressed in the child's: w' = E^T w, v' = E^T (v + w x r).
    pub(super) fn motion_down(&self, a: &mut Arena, (w, v): &Spatial) -> Spatial {
        let wr = cross(a, w, &self.r);
        let v = [0, 1, 2].map(|k| a.add_grouped(&[v[k], wr[k]]));
        (self.down(a, w), self.down(a, &v))
    }

    /// The child's angular velocity, angular acceleration and the classical (not spatial) linear
    /// acceleration of its origin, in its frame, from the parent's (w, wd, acc), with the joint's
    /// `rate` and `accel`:
    ///
    /// ```text
    /// acc' = E^T (acc + wd x r + w x (w x r))    (+ 2 w' x e_z rate + e_z accel, prismatic)
    /// w'   = E^T w                                (+ e_z rate, revolute)
    /// wd'  = E^T wd                               (+ (E^T w) x e_z rate + e_z accel, revolute)
    /// ```
    ///
    /// The linear velocities drop out: a body's force needs only these three (see [`body_force`]).
    pub(super) fn classical_down(
        &self,
        a: &mut Arena,
        (w, wd, acc): (&V3, &V3, &V3),
        rate: Id,
        accel: Id,
    ) -> (V3, V3, V3) {
        let wr = cross(a, w, &self.r);
        let wwr = cross(a, w, &wr);
        let wdr = cross(a, wd, &self.r);
        let at = [0, 1, 2].map(|k| a.add_grouped(&[acc[k], wdr[k], wwr[k]]));
        let (mut wc, mut wdc, mut ac) = (self.down(a, w), self.down(a, wd), self.down(a, &at));
        if self.revolute {
            // (E^T w) x e_z rate = (w'_y rate, -w'_x rate, 0), before w' takes the joint's rate.
            let (p, q) = (a.mul(&[wc[1], rate]), a.mul(&[wc[0], rate]));
            wdc[0] = a.add_grouped(&[wdc[0], p]);
            wdc[1] = gsub(a, wdc[1], q);
            wdc[2] = a.add_grouped(&[wdc[2], accel]);
            wc[2] = a.add_grouped(&[wc[2], rate]);
        } else {
            // The Coriolis acceleration 2 w' x e_z rate = 2 rate (w'_y, -w'_x, 0).
            let two = a.num(2.0);
            let (p, q) = (a.mul(&[two, wc[1], rate]), a.mul(&[two, wc[0], rate]));
            ac[0] = a.add_grouped(&[ac[0], p]);
            ac[1] = gsub(a, ac[1], q);
            ac[2] = a.add_grouped(&[ac[2], accel]);
        }
        (wc, wdc, ac)
    }

    /// E^T u: a vector in the parent's axes in the child's.
    fn down(&self, a: &mut Arena, u: &V3) -> V3 {
        let kt = self.k.transpose();
        let mut u = const_mul(a, &kt, u);
        if let Some(z) = &self.rot {
            u = z.apply_t(a, &u);
        }
        u
    }

    /// An inertia in the child's frame expressed in the parent's through the joint's constant part
    /// (K, then the origin shift r), as at q = 0; the whole transfer turns by Rz(q + delta) first.
    fn inertia_up_fixed(&self, a: &mut Arena, x: &Inertia) -> Inertia {
        let turned = const_rotate(a, &self.k, x);
        shift(a, &self.r, &turned)
    }

    /// The child's spatial velocity in its frame: the parent's `vel` carried down by
    /// [`Self::motion_down`] plus the joint's own `rate`, about z (revolute) or along it (prismatic).
    pub(super) fn velocity_down(&self, a: &mut Arena, vel: &Spatial, rate: Id) -> Spatial {
        let (mut w, mut v) = self.motion_down(a, vel);
        if self.revolute {
            w[2] = a.add_grouped(&[w[2], rate]);
        } else {
            v[2] = a.add_grouped(&[v[2], rate]);
        }
        (w, v)
    }
}

/// The unit motion about z, (e_z; 0) when `angular`, else along it, (0; e_z).
pub(super) fn z_motion(a: &mut Arena, angular: bool) -> Spatial {
    let (zero, one) = (a.num(0.0), a.num(1.0));
    let ez = [zero, zero, one];
    if angular {
        (ez, [zero; 3])
    } else {
        ([zero; 3], ez)
    }
}

/// `u x v` with the difference kept whole (see [`Arena::add_grouped`]).
pub(super) fn cross(a: &mut Arena, u: &V3, v: &V3) -> V3 {
    let term = |a: &mut Arena, i: usize, j: usize| {
        let p = a.mul(&[u[i], v[j]]);
        let q = a.mul(&[u[j], v[i]]);
        gsub(a, p, q)
    };
    [term(a, 1, 2), term(a, 2, 0), term(a, 0, 1)]
}

/// v x m for motions m = (w; v) x (w2; v2) = (w x w2; w x v2 + v x w2), the motion cross product.
pub(super) fn motion_cross(a: &mut Arena, (w, v): &Spatial, (w2, v2): &Spatial) -> Spatial {
    let ww = cross(a, w, w2);
    let (wv, vw) = (cross(a, w, v2), cross(a, v, w2));
    (ww, [0, 1, 2].map(|k| a.add_grouped(&[wv[k], vw[k]])))
}

/// v x* f for a motion (w; v) and a force (n; f): (w x n + v x f; w x f), the force cross product.
pub(super) fn force_cross(a: &mut Arena, (w, v): &Spatial, (n, f): &Spatial) -> Spatial {
    let (wn, vf) = (cross(a, w, n), cross(a, v, f));
    let wf = cross(a, w, f);
    ([0, 1, 2].map(|k| a.add_grouped(&[wn[k], vf[k]])), wf)
}

/// Ibar u for the rotational inertia Ibar of `x` (about the frame's origin).
fn ibar_times(a: &mut Arena, x: &Inertia, u: &V3) -> V3 {
    [0, 1, 2].map(|r| {
        let t: Vec<Id> = (0..3).map(|c| a.mul(&[x.i[sym(r, c)], u[c]])).collect();
        a.add_grouped(&t)
    })
}

/// The spatial force I (w; v) = (Ibar w + h x v; m v - h x w) of an inertia moving with (w; v).
pub(super) fn inertia_times(a: &mut Arena, x: &Inertia, (w, v): &Spatial) -> Spatial {
    let iw = ibar_times(a, x, w);
    let (hv, hw) = (cross(a, &x.h, v), cross(a, &x.h, w));
    let n = [0, 1, 2].map(|k| a.add_grouped(&[iw[k], hv[k]]));
    let f = [0, 1, 2].map(|k| {
        let mv = a.mul(&[x.m, v[k]]);
        gsub(a, mv, hw[k])
    });
    (n, f)
}

/// The force f = I a + v x* (I v) a body of inertia `x` (m, h = m c, Ibar about the frame's origin)
/// needs, from its angular velocity w, angular acceleration wd and the classical acceleration a' of
/// the frame's origin (a' = vd + w x v for the spatial acceleration (wd; vd) and velocity (w; v)):
///
/// ```text
/// n = Ibar wd + w x (Ibar w) + h x a'
/// f = m a' - h x wd - w x (h x w)
/// ```
///
/// This is I a + v x* (I v) written out: v x* (I v) = (w x (Ibar w + h x v) + v x (m v - h x w);
/// w x (m v - h x w)), where v x (m v) vanishes and w x (h x v) - v x (h x w) = h x (w x v) by the
/// Jacobi identity. The linear velocity does not appear, and it takes three cross products and two
/// inertia products where [`inertia_times`] twice and [`force_cross`] take seven and two.
pub(super) fn body_force(a: &mut Arena, x: &Inertia, w: &V3, wd: &V3, acc: &V3) -> Spatial {
    let (iwd, iw) = (ibar_times(a, x, wd), ibar_times(a, x, w));
    let gyro = cross(a, w, &iw);
    let ha = cross(a, &x.h, acc);
    let n = [0, 1, 2].map(|k| a.add_grouped(&[iwd[k], gyro[k], ha[k]]));
    let hwd = cross(a, &x.h, wd);
    let hw = cross(a, &x.h, w);
    let whw = cross(a, w, &hw);
    let f = [0, 1, 2].map(|k| {
        let ma = a.mul(&[x.m, acc[k]]);
        let (n1, n2) = (a.neg(hwd[k]), a.neg(whw[k]));
        a.add_grouped(&[ma, n1, n2])
    });
    (n, f)
}

/// The sum of inertias in one frame, entry by entry (partial sums kept whole, see
/// [`Arena::add_grouped`]).
fn total(a: &mut Arena, xs: &[Inertia]) -> Inertia {
    Inertia {
        m: a.add_grouped(&xs.iter().map(|x| x.m).collect::<Vec<_>>()),
        h: [0, 1, 2].map(|k| a.add_grouped(&xs.iter().map(|x| x.h[k]).collect::<Vec<_>>())),
        i: [0, 1, 2, 3, 4, 5]
            .map(|k| a.add_grouped(&xs.iter().map(|x| x.i[k]).collect::<Vec<_>>())),
    }
}

/// `body`, each link's own inertia, with the part its revolute joint cannot move handed to the
/// parent (the regrouping of Khalil and Kleinfinger, applied numerically or symbolically alike).
///
/// A part dI of the child's inertia with dI S = 0 and invariant under Rz (a "rod" along the joint
/// axis: the mass m, the first moment h_z e_z and yy (e_x e_x^T + e_y e_y^T)) has, for any joint
/// angle and rate, the kinetic and potential energy it would have fixed to the parent: S = (e_z; 0)
/// adds nothing to its velocity, and X(q)^T dI X(q) does not depend on q. So moving it to the parent
/// (through the joint's constant part K, r) leaves the Lagrangian, and every joint torque of the
/// recursion, unchanged (M, the Christoffel-consistent C and G depend on the Lagrangian only), while
/// the child keeps (0, (h_x, h_y, 0), (xx - yy, 0, zz, xy, xz, yz)): no mass, and fewer products in
/// I a + v x* I v and in the composites. Children are handled before their parents, so a part can
/// travel up several joints; the composite of a revolute joint's subtree then has no mass, z first
/// moment or yy. An axisymmetric wheel keeps its spin inertia zz alone. Prismatic joints and the
/// base keep theirs.
fn regroup(a: &mut Arena, links: &[Link], body: &mut [Inertia]) {
    let zero = a.num(0.0);
    for l in links.iter().rev() {
        if !l.revolute {
            continue;
        }
        let x = body[l.child];
        let yy = x.i[1];
        let part = Inertia {
            m: x.m,
            h: [zero, zero, x.h[2]],
            i: [yy, yy, zero, zero, zero, zero],
        };
        body[l.child] = Inertia {
            m: zero,
            h: [x.h[0], x.h[1], zero],
            i: [gsub(a, x.i[0], yy), zero, x.i[2], x.i[3], x.i[4], x.i[5]],
        };
        let moved = l.inertia_up_fixed(a, &part);
        body[l.parent] = total(a, &[body[l.parent], moved]);
    }
}

/// The recursion's constant model: joint transforms, each link's own inertia and the composites.
pub(super) struct Recursion {
    /// Joint transforms in [`Robot::joints`] order (parents before children).
    pub(super) links: Vec<Link>,
    /// Each link's own inertia in its frame, regrouped (`regroup`): a revolute joint's child has
    /// handed the part its joint cannot move to its parent.
    pub(super) body: Vec<Inertia>,
    /// Each link's composite inertia (its subtree, regrouped: so without its mass, z first moment
    /// and yy when its joint is revolute) in its frame; the base's is the whole robot.
    pub(super) comp: Vec<Inertia>,
    /// The joint moving each link (None for the base).
    pub(super) parent_joint: Vec<Option<usize>>,
    /// The base link.
    pub(super) base: usize,
}

impl Recursion {
    /// The path from joint `i` to the base: for each joint transform to apply in turn (its index
    /// in `links`), the joint whose frame the result is in, or None for the base frame.
    pub(super) fn walk_up(&self, i: usize) -> Vec<(usize, Option<usize>)> {
        let mut path = Vec::new();
        let mut at = Some(i);
        while let Some(j) = at {
            let next = self.parent_joint[self.links[j].parent];
            path.push((j, next));
            at = next;
        }
        path
    }
}

/// Builds the frames, transforms and composite inertias of `robot` (the backward pass of the
/// CRBA); `q_arm` holds the symbols of q_f[5..].
pub(super) fn recursion(
    a: &mut Arena,
    robot: &Robot,
    p: &ParamSet,
    q_arm: &[Id],
) -> Result<Recursion, Error> {
    recursion_with(a, robot, p, q_arm, None)
}

/// [`recursion`], with each link's own inertia taken from `standard` when given: per link, in
/// [`Robot::links`] order, (m, h = m c, Ibar about the link origin) in link axes, which the
/// identification regressor makes symbols of (the dynamics are linear in them).
pub(super) fn recursion_with(
    a: &mut Arena,
    robot: &Robot,
    p: &ParamSet,
    q_arm: &[Id],
    standard: Option<&[Inertia]>,
) -> Result<Recursion, Error> {
    let coords = joint_coords(robot)?;
    let zero = a.num(0.0);
    let nl = robot.links.len();
    let (frame, jframes) = joint_frames(robot, &coords);
    let links: Vec<Link> = robot
        .joints
        .iter()
        .zip(&coords)
        .zip(&jframes)
        .map(|((j, &coord), jf)| {
            let qp = frame[j.parent].transpose();
            let k = jf.k;
            let revolute = j.kind != JointKind::Prismatic;
            let arm = coord >= ARM0;
            let r0 = qp * j.origin_translation;
            let mut r = [0, 1, 2].map(|c| a.num(r0[c]));
            if arm && !revolute {
                let q = q_arm[coord - ARM0];
                for (c, rc) in r.iter_mut().enumerate() {
                    let kq = a.num(k[(c, 2)]);
                    let t = a.mul(&[kq, q]);
                    *rc = a.add_grouped(&[*rc, t]);
                }
            }
            let rot = (arm && revolute).then(|| ZRot::new(a, q_arm[coord - ARM0], jf.offset));
            Link {
                parent: j.parent,
                child: j.child,
                coord,
                revolute,
                rot,
                k,
                r,
            }
        })
        .collect();
    // Each body's own inertia in its frame F(L): c_F = Q^T c, I_F = Q^T I_c Q, about the origin.
    let mut body: Vec<Inertia> = (0..nl)
        .map(|l| {
            let qt = frame[l].transpose();
            if let Some(own) = standard {
                // About the origin already: only the axes turn into F(L).
                return const_rotate(a, &qt, &own[l]);
            }
            let bp = &p.bodies[l];
            let c = const_mul(a, &qt, &bp.com);
            let ic = Inertia {
                m: bp.mass,
                h: [zero; 3],
                i: [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]
                    .map(|(r, s)| bp.inertia.get(r, s)),
            };
            let rotated = const_rotate(a, &qt, &ic);
            // About the origin: the centre of mass sits at c, so shift by r = c from a zero h.
            shift(a, &c, &rotated)
        })
        .collect();
    regroup(a, &links, &mut body);
    let mut parts: Vec<Vec<Inertia>> = body.iter().map(|b| vec![*b]).collect();
    // Backward pass: children are finished before their parent joint is reached.
    let mut comp: Vec<Inertia> = body.clone();
    for l in links.iter().rev() {
        let ic = total(a, &parts[l.child]);
        comp[l.child] = ic;
        let rotated = match &l.rot {
            Some(z) => z.inertia(a, &ic),
            None => ic,
        };
        parts[l.parent].push(l.inertia_up_fixed(a, &rotated));
    }
    let base = robot.base_link;
    comp[base] = total(a, &parts[base]);
    let mut parent_joint: Vec<Option<usize>> = vec![None; nl];
    for (i, l) in links.iter().enumerate() {
        parent_joint[l.child] = Some(i);
    }
    Ok(Recursion {
        links,
        body,
        comp,
        parent_joint,
        base,
    })
}

/// M_f (NF x NF, symmetric by construction) and G_f (NF x 1), NF = NQ + 2, from the recursion;
/// `theta` is the yaw, `gravity` the magnitude g0 along world -z.
pub(super) fn mass_and_gravity(
    a: &mut Arena,
    rec: &Recursion,
    gravity: f64,
    theta: Id,
    nf: usize,
) -> (Matrix, Matrix) {
    let zero = a.num(0.0);
    let base = rec.comp[rec.base];
    let mut mf = Matrix::filled(nf, nf, zero);
    mf.set(0, 0, base.m);
    mf.set(1, 1, base.m);
    let (cs, sn) = (a.cos(theta), a.sin(theta));
    let set_sym = |mf: &mut Matrix, r: usize, c: usize, v: Id| {
        mf.set(r, c, v);
        mf.set(c, r, v);
    };
    // Theta's column: S = (e_z; 0) at the base origin.
    let ez = z_motion(a, true);
    let (theta_n, theta_f) = inertia_times(a, &base, &ez);
    set_sym(&mut mf, 2, 2, theta_n[2]);
    let (mx, my) = yaw_rotate(a, cs, sn, theta_f[0], theta_f[1]);
    set_sym(&mut mf, 0, 2, mx);
    set_sym(&mut mf, 1, 2, my);
    for (i, l) in rec.links.iter().enumerate() {
        let s = l.subspace(a);
        let mut force = inertia_times(a, &rec.comp[l.child], &s);
        set_sym(&mut mf, l.coord, l.coord, l.along(&force));
        for (at, reached) in rec.walk_up(i) {
            force = rec.links[at].force_up(a, &force);
            match reached {
                Some(j) => {
                    let lj = &rec.links[j];
                    set_sym(&mut mf, lj.coord, l.coord, lj.along(&force));
                }
                None => {
                    set_sym(&mut mf, 2, l.coord, force.0[2]);
                    let (mx, my) = yaw_rotate(a, cs, sn, force.1[0], force.1[1]);
                    set_sym(&mut mf, 0, l.coord, mx);
                    set_sym(&mut mf, 1, l.coord, my);
                }
            }
        }
    }
    // Gravity: g in each frame, forward; G_f from the composites' first moments.
    let g0 = a.num(-gravity);
    let mut g_in: Vec<V3> = vec![[zero, zero, g0]; rec.comp.len()];
    let mut gf = Matrix::zeros(a, nf, 1);
    for l in &rec.links {
        let kt = l.k.transpose();
        let gk = const_mul(a, &kt, &g_in[l.parent]);
        let g = match &l.rot {
            Some(z) => z.apply_t(a, &gk),
            None => gk,
        };
        g_in[l.child] = g;
        let ic = rec.comp[l.child];
        let v = if l.revolute {
            let (gxhy, gyhx) = (a.mul(&[g[0], ic.h[1]]), a.mul(&[g[1], ic.h[0]]));
            gsub(a, gxhy, gyhx)
        } else {
            let mg = a.mul(&[ic.m, g[2]]);
            a.neg(mg)
        };
        gf.set(l.coord, 0, v);
    }
    (mf, gf)
}
