//! The `Dynamics` trait every generated robot model implements.
//!
//! The controller is generic over this trait. Dimensions are const generics
//! because stable Rust cannot size an `SMatrix` by an associated constant:
//! NQ = 3 + n coordinates q = (x, y, theta, q_r), NV = 2 + n independent
//! velocities nu = (v, omega, qdot_r), NU = 2 + n inputs
//! tau = (tau_R, tau_L, tau_r), NC nonholonomic constraints.

use nalgebra::{RealField, SMatrix, SVector};

/// The kind of an arm joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis within position limits (rad, N m).
    Revolute,
    /// Rotation without position limits (rad, N m).
    Continuous,
    /// Translation along the joint axis (m, N).
    Prismatic,
}

impl JointKind {
    /// Whether the coordinate is a length (m) and its effort a force (N).
    pub const fn is_linear(self) -> bool {
        matches!(self, JointKind::Prismatic)
    }
}

/// One joint as the robot's description gives it: an arm coordinate (`ARM_JOINTS`) or a driven
/// wheel (`WHEEL_JOINTS`, whose position bounds are always infinite: a wheel turns without end).
///
/// Units follow the kind: rad, rad/s and N m for revolute and continuous joints, m, m/s and N
/// for prismatic ones. A bound the description does not give is infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmJoint {
    /// Joint name in the description.
    pub name: &'static str,
    /// Revolute, continuous or prismatic.
    pub kind: JointKind,
    /// Lower position bound (-inf when absent, always for a continuous joint).
    pub lower: f64,
    /// Upper position bound (+inf when absent, always for a continuous joint).
    pub upper: f64,
    /// Bound of |effort| (+inf when absent).
    pub effort: f64,
    /// Bound of |velocity| (+inf when absent).
    pub velocity: f64,
}

impl ArmJoint {
    /// A continuous joint called `name` with no limit of any kind (a hand-written model's unrated
    /// wheel, or a freely turning joint).
    pub const fn continuous(name: &'static str) -> Self {
        Self {
            name,
            kind: JointKind::Continuous,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            effort: f64::INFINITY,
            velocity: f64::INFINITY,
        }
    }

    /// Whether both position bounds are finite.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }
}

/// The five reduced terms at one state, as [`Dynamics::reduced_dynamics`] returns them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducedTerms<T: RealField + Copy, const NQ: usize, const NV: usize, const NU: usize> {
    /// Mbar(q) = S^T M S, NV x NV.
    pub mbar: SMatrix<T, NV, NV>,
    /// Cbar(q, nu) = S^T (M Sdot + C S), NV x NV.
    pub cbar: SMatrix<T, NV, NV>,
    /// Gbar(q) = S^T G, NV.
    pub gbar: SVector<T, NV>,
    /// Bbar(q) = S^T B, NV x NU.
    pub bbar: SMatrix<T, NV, NU>,
    /// S(q), NQ x NV.
    pub s: SMatrix<T, NQ, NV>,
}

/// What one forward-dynamics evaluation reads, as [`Dynamics::reduced_forward_terms`] returns it:
/// Mbar nudot = Bbar tau - h and qd = S nu.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardTerms<T: RealField + Copy, const NQ: usize, const NV: usize, const NU: usize> {
    /// Mbar(q) = S^T M S, NV x NV.
    pub mbar: SMatrix<T, NV, NV>,
    /// h(q, nu) = Cbar(q, nu) nu + Gbar(q), NV.
    pub bias: SVector<T, NV>,
    /// Bbar(q) = S^T B, NV x NU.
    pub bbar: SMatrix<T, NV, NU>,
    /// qd = S(q) nu, NQ.
    pub qd: SVector<T, NQ>,
}

/// The partials of the reduced inverse-dynamics residual r(q, nu, a, tau) = Mbar(q) a +
/// Cbar(q, nu) nu + Gbar(q) - Bbar(q) tau and of the kinematics qd = S(q) nu at one point, as
/// [`Dynamics::reduced_dynamics_partials`] returns them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResidualPartials<T: RealField + Copy, const NQ: usize, const NV: usize> {
    /// dr/dq, NV x NQ: entry (i, j) is d r_i / d q_j.
    pub dr_dq: SMatrix<T, NV, NQ>,
    /// dr/dnu, NV x NV: entry (i, j) is d r_i / d nu_j.
    pub dr_dnu: SMatrix<T, NV, NV>,
    /// d(S(q) nu)/dq, NQ x NQ: entry (i, j) is d qd_i / d q_j at fixed nu.
    pub dqd_dq: SMatrix<T, NQ, NQ>,
}

/// Forward dynamics nudot = f(q, nu, tau) and its partials, as
/// [`Dynamics::reduced_forward_dynamics_derivatives`] returns them. With the state (q, nu) and
/// qd = S(q) nu, the kinematics' partials are `dqd_dq` and d qd/d nu = S(q)
/// ([`Dynamics::null_space`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardDerivatives<
    T: RealField + Copy,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
> {
    /// nudot = Mbar^-1 (Bbar tau - Cbar nu - Gbar), NV.
    pub nudot: SVector<T, NV>,
    /// d nudot / d q = -Mbar^-1 dr/dq at a = nudot, NV x NQ.
    pub dnudot_dq: SMatrix<T, NV, NQ>,
    /// d nudot / d nu = -Mbar^-1 dr/dnu, NV x NV.
    pub dnudot_dnu: SMatrix<T, NV, NV>,
    /// d nudot / d tau = Mbar^-1 Bbar, NV x NU.
    pub dnudot_dtau: SMatrix<T, NV, NU>,
    /// d(S(q) nu)/dq, NQ x NQ.
    pub dqd_dq: SMatrix<T, NQ, NQ>,
}

/// The factorisation Mbar = L^T D L of a reduced mass matrix, as [`Dynamics::factor_reduced_mass`]
/// returns it: L (NV x NV) unit lower triangular, D (NV) the positive pivots.
///
/// This is Featherstone's ordering (eliminating from the last coordinate to the first), the one that
/// keeps the branch-induced zeros of a tree's mass matrix: L_kj can be nonzero only when coordinate j
/// is an ancestor of coordinate k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassFactor<T: RealField + Copy, const NV: usize> {
    /// L, unit lower triangular.
    pub l: SMatrix<T, NV, NV>,
    /// The diagonal of D, every entry positive.
    pub d: SVector<T, NV>,
}

impl<T: RealField + Copy, const NV: usize> MassFactor<T, NV> {
    /// The dense factorisation Mbar = L^T D L of a symmetric `m` (k = NV-1 down to 0:
    /// D_k = H_kk, L_ki = H_ki / D_k, H_ij -= L_ki H_kj for i < k, j <= i), no pivoting; `None` when
    /// a pivot is not positive and finite.
    pub fn dense(m: &SMatrix<T, NV, NV>) -> Option<Self> {
        let mut h = *m;
        let mut l = SMatrix::<T, NV, NV>::identity();
        let mut d = SVector::<T, NV>::zeros();
        for k in (0..NV).rev() {
            let dk = h[(k, k)];
            if !(dk > T::zero() && dk.is_finite()) {
                return None;
            }
            d[k] = dk;
            for i in (0..k).rev() {
                let a = h[(k, i)] / dk;
                for j in 0..=i {
                    let hkj = h[(k, j)];
                    h[(i, j)] -= a * hkj;
                }
                l[(k, i)] = a;
            }
        }
        Some(MassFactor { l, d })
    }

    /// x (NV) with L^T D L x = b: L^T z = b, D y = z, L x = y (dense).
    pub fn solve(&self, b: &SVector<T, NV>) -> SVector<T, NV> {
        let mut x = *b;
        for k in (0..NV).rev() {
            for i in 0..k {
                let v = self.l[(k, i)] * x[k];
                x[i] -= v;
            }
        }
        for k in 0..NV {
            x[k] /= self.d[k];
        }
        for k in 0..NV {
            for i in 0..k {
                let v = self.l[(k, i)] * x[i];
                x[k] -= v;
            }
        }
        x
    }

    /// L^T D L, the matrix the factor is of.
    pub fn product(&self) -> SMatrix<T, NV, NV> {
        self.l.transpose() * SMatrix::<T, NV, NV>::from_diagonal(&self.d) * self.l
    }
}

/// Constrained Lagrangian dynamics M qdd + C qd + G = B tau + A^T lambda, A qd = 0,
/// and the reduced dynamics Mbar nudot + Cbar nu + Gbar = Bbar tau with qd = S nu.
pub trait Dynamics<
    T: RealField + Copy,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
>
{
    /// Module name of the robot.
    const NAME: &'static str;
    /// Names of q: "x", "y", "theta", then the arm joint names.
    const COORDINATES: [&'static str; NQ];
    /// Names of nu: "v", "omega", then the arm joint names.
    const VELOCITIES: [&'static str; NV];
    /// Names of tau: right wheel joint, left wheel joint, then the arm joint names.
    const INPUTS: [&'static str; NU];
    /// The arm coordinates q_r as the description gives them (NV - 2 entries): kind and limits.
    const ARM_JOINTS: &'static [ArmJoint];
    /// The driven wheels' joints (right, left) as the description gives them: kind, and the
    /// `effort` (N m at the wheel) and `velocity` (rad/s) limits, infinite where it gives none.
    const WHEEL_JOINTS: [ArmJoint; 2];
    /// Names of the model's parameters (`m_<link>`, `cx_<link>`, ..., `wheel_radius`), in the
    /// declaration order of its `Params`; empty for a numeric model.
    const PARAM_NAMES: &'static [&'static str];

    /// Wheel radius r, m.
    fn wheel_radius(&self) -> T;
    /// Half the distance between the wheel centres l, m.
    fn axle_half_length(&self) -> T;
    /// Axle midpoint a = (a_x, a_y) in the base frame, m (the paper's d is -a_x).
    fn axle_offset(&self) -> [T; 2];
    /// Wheel spin signs (s_R, s_L): +1 when the joint axis points along +y of the
    /// base frame, -1 along -y; phidot_R = s_R (v + l omega) / r, phidot_L = s_L (v - l omega) / r.
    fn wheel_signs(&self) -> [T; 2];

    /// M(q), NQ x NQ, symmetric positive definite.
    fn mass_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NQ>;
    /// C(q, qd), NQ x NQ, with Mdot - 2C skew.
    fn coriolis_matrix(&self, q: &SVector<T, NQ>, qd: &SVector<T, NQ>) -> SMatrix<T, NQ, NQ>;
    /// G(q), NQ.
    fn gravity_vector(&self, q: &SVector<T, NQ>) -> SVector<T, NQ>;
    /// A(q), NC x NQ.
    fn constraint_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NC, NQ>;
    /// S(q), NQ x NV, with A S = 0.
    fn null_space(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NV>;
    /// B(q), NQ x NU.
    fn input_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NU>;
    /// Mbar(q) = S^T M S, NV x NV.
    fn reduced_mass_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NV>;
    /// Cbar(q, nu) = S^T (M Sdot + C S), NV x NV.
    fn reduced_coriolis_matrix(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
    ) -> SMatrix<T, NV, NV>;
    /// Gbar(q) = S^T G, NV.
    fn reduced_gravity_vector(&self, q: &SVector<T, NQ>) -> SVector<T, NV>;
    /// Bbar(q) = S^T B, NV x NU.
    fn reduced_input_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NU>;

    /// (Mbar, Cbar, Gbar, Bbar, S) at (q, nu) in one call. Generated models override this with
    /// one fused function whose terms share their trigonometry; this default calls the five
    /// functions separately.
    fn reduced_dynamics(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
    ) -> ReducedTerms<T, NQ, NV, NU> {
        ReducedTerms {
            mbar: self.reduced_mass_matrix(q),
            cbar: self.reduced_coriolis_matrix(q, nu),
            gbar: self.reduced_gravity_vector(q),
            bbar: self.reduced_input_matrix(q),
            s: self.null_space(q),
        }
    }

    /// The bias b(q, qd) = C(q, qd) qd + G(q), NQ, of M qdd + b = B tau + A^T lambda (recursive
    /// Newton-Euler with qdd = 0). Generated models override this with a symbolic recursive
    /// Newton-Euler pass, which never forms the NQ x NQ matrix; this default forms it and multiplies.
    fn bias(&self, q: &SVector<T, NQ>, qd: &SVector<T, NQ>) -> SVector<T, NQ> {
        self.coriolis_matrix(q, qd) * qd + self.gravity_vector(q)
    }

    /// The reduced bias h(q, nu) = Cbar(q, nu) nu + Gbar(q), NV. Generated models override this
    /// with Cbar contracted with nu symbolically, which never forms the NV x NV matrix; this
    /// default forms it and multiplies.
    fn reduced_bias(&self, q: &SVector<T, NQ>, nu: &SVector<T, NV>) -> SVector<T, NV> {
        self.reduced_coriolis_matrix(q, nu) * nu + self.reduced_gravity_vector(q)
    }

    /// The coordinates whose sine and cosine [`Dynamics::reduced_forward_terms_trig`] reads from its
    /// `sc` argument (the joint angles of the fused terms). None by default, where that method
    /// ignores `sc`.
    fn forward_trig_mask(&self) -> [bool; NQ] {
        [false; NQ]
    }

    /// (sin q_i, cos q_i) of the coordinates of [`Dynamics::forward_trig_mask`], (0, 1) elsewhere:
    /// the `sc` with which [`Dynamics::reduced_forward_terms_trig`] is
    /// [`Dynamics::reduced_forward_terms`] to the bit.
    fn forward_trig(&self, q: &SVector<T, NQ>) -> [(T, T); NQ] {
        let _ = q;
        [(T::zero(), T::one()); NQ]
    }

    /// [`Dynamics::reduced_forward_terms`] with the sines and cosines of the coordinates marked in
    /// [`Dynamics::forward_trig_mask`] given, `sc[i]` = (sin q_i, cos q_i). An integrator that has
    /// them for a nearby angle (an RK4 stage, from its step's first stage) rotates them by the
    /// increment ([`crate::trig::rotate`]) instead of evaluating each angle again. This default
    /// ignores `sc`.
    fn reduced_forward_terms_trig(
        &self,
        sc: &[(T, T); NQ],
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
    ) -> ForwardTerms<T, NQ, NV, NU> {
        let _ = sc;
        self.reduced_forward_terms(q, nu)
    }

    /// (Mbar, h = Cbar nu + Gbar, Bbar, qd = S nu) at (q, nu) in one call, what a forward-dynamics
    /// step Mbar nudot = Bbar tau - h reads. Generated models override this with one fused
    /// function; this default builds it from [`Dynamics::reduced_dynamics`].
    fn reduced_forward_terms(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
    ) -> ForwardTerms<T, NQ, NV, NU> {
        let r = self.reduced_dynamics(q, nu);
        ForwardTerms {
            mbar: r.mbar,
            bias: r.cbar * nu + r.gbar,
            bbar: r.bbar,
            qd: r.s * nu,
        }
    }

    /// Mbar = L^T D L of `mbar`, this model's Mbar at some q (L unit lower triangular, D diagonal,
    /// [`MassFactor`]); `None` when `mbar` is not positive definite (a pivot not positive and finite).
    /// Generated models override this with straight-line code over the structural nonzeros of their
    /// Mbar; this default is the dense [`MassFactor::dense`].
    fn factor_reduced_mass(&self, mbar: &SMatrix<T, NV, NV>) -> Option<MassFactor<T, NV>> {
        MassFactor::dense(mbar)
    }

    /// The factor of Mbar(q) ([`Dynamics::factor_reduced_mass`] of [`Dynamics::reduced_mass_matrix`]).
    fn reduced_mass_factor(&self, q: &SVector<T, NQ>) -> Option<MassFactor<T, NV>> {
        self.factor_reduced_mass(&self.reduced_mass_matrix(q))
    }

    /// x (NV) with Mbar x = b from the factor Mbar = L^T D L. Generated models override this with
    /// straight-line code over the structural nonzeros of L; this default is [`MassFactor::solve`].
    fn solve_reduced_mass(&self, f: &MassFactor<T, NV>, b: &SVector<T, NV>) -> SVector<T, NV> {
        f.solve(b)
    }

    /// Bbar x (NV) for `bbar`, this model's Bbar at some q. Generated models read only its
    /// structural nonzeros; this default is the dense product.
    fn reduced_input_map(&self, bbar: &SMatrix<T, NV, NU>, x: &SVector<T, NU>) -> SVector<T, NV> {
        bbar * x
    }

    /// Bbar^T x (NU), as [`Dynamics::reduced_input_map`]; with x = nu, the input-joint rates.
    fn reduced_input_map_transpose(
        &self,
        bbar: &SMatrix<T, NV, NU>,
        x: &SVector<T, NV>,
    ) -> SVector<T, NU> {
        bbar.tr_mul(x)
    }

    /// Forward dynamics: nudot (NV) solving Mbar(q) nudot = Bbar(q) tau - (Cbar(q, nu) nu + Gbar(q));
    /// `None` when Mbar is not positive definite or the result is not finite. Generated models
    /// override this with their sparse factorisation; this default solves by nalgebra's Cholesky.
    fn reduced_forward_dynamics(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        tau: &SVector<T, NU>,
    ) -> Option<SVector<T, NV>> {
        let r = self.reduced_forward_terms(q, nu);
        let x = r.mbar.cholesky()?.solve(&(r.bbar * tau - r.bias));
        x.iter().all(|v| v.is_finite()).then_some(x)
    }

    /// Inverse dynamics: the joint torques tau (NU) of the reduced torque
    /// taubar = Mbar(q) nudot + Cbar(q, nu) nu + Gbar(q), tau = Bbar^+ taubar, the least-squares
    /// solution of Bbar tau = taubar (exact when Bbar has full column rank; the controller's
    /// computed-torque convention, which for Bbar = blockdiag(Bbar_v, I) is Bbar_v^-1 on the wheels
    /// and the identity on the arm). `None` when Bbar lacks full column rank or the result is not
    /// finite. This default solves the normal equations Bbar^T Bbar tau = Bbar^T taubar by Cholesky.
    fn inverse_dynamics(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        nudot: &SVector<T, NV>,
    ) -> Option<SVector<T, NU>> {
        let r = self.reduced_forward_terms(q, nu);
        let taubar = r.mbar * nudot + r.bias;
        let tau = (r.bbar.transpose() * r.bbar)
            .cholesky()?
            .solve(&r.bbar.tr_mul(&taubar));
        tau.iter().all(|v| v.is_finite()).then_some(tau)
    }
    /// The partials of r(q, nu, a, tau) = Mbar(q) a + Cbar(q, nu) nu + Gbar(q) - Bbar(q) tau with
    /// respect to q (NV x NQ) and nu (NV x NV), and of qd = S(q) nu with respect to q (NQ x NQ).
    /// Generated models override this with the symbolic partials of the contracted residual; this
    /// default takes central differences of [`Dynamics::reduced_dynamics`] and
    /// [`Dynamics::null_space`]: in q with the step eps^(1/3) (1 + |q_j|) (relative error about
    /// eps^(2/3), 4e-11 in f64), in nu of the only term that depends on nu, Cbar(q, nu) nu, with
    /// the step 1 + |nu_j| (a quadratic in nu, whose central difference is exact up to rounding).
    fn reduced_dynamics_partials(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        a: &SVector<T, NV>,
        tau: &SVector<T, NU>,
    ) -> ResidualPartials<T, NQ, NV> {
        let r = |q: &SVector<T, NQ>, nu: &SVector<T, NV>| {
            let t = self.reduced_dynamics(q, nu);
            t.mbar * a + t.cbar * nu + t.gbar - t.bbar * tau
        };
        let qd = |q: &SVector<T, NQ>| self.null_space(q) * nu;
        let small = T::default_epsilon().cbrt();
        ResidualPartials {
            dr_dq: central_differences(q, small, |x| r(x, nu)),
            dr_dnu: central_differences(nu, T::one(), |x| self.reduced_coriolis_matrix(q, x) * x),
            dqd_dq: central_differences(q, small, qd),
        }
    }

    /// Forward dynamics nudot = f(q, nu, tau), solving Mbar(q) nudot = Bbar(q) tau - Cbar nu - Gbar,
    /// and its partials by the residual route: with r(q, nu, f, tau) = 0,
    /// d f/d q = -Mbar^-1 dr/dq and d f/d nu = -Mbar^-1 dr/dnu at a = f (NV x NQ, NV x NV), and
    /// d f/d tau = Mbar^-1 Bbar (NV x NU); plus d(S nu)/dq (NQ x NQ). Reads
    /// [`Dynamics::reduced_forward_terms`] and [`Dynamics::reduced_dynamics_partials`] once each and
    /// factors Mbar once. `None` when Mbar is not numerically positive definite or a result is
    /// not finite (a non-finite state); never panics, never allocates.
    fn reduced_forward_dynamics_derivatives(
        &self,
        q: &SVector<T, NQ>,
        nu: &SVector<T, NV>,
        tau: &SVector<T, NU>,
    ) -> Option<ForwardDerivatives<T, NQ, NV, NU>> {
        let terms = self.reduced_forward_terms(q, nu);
        // The one factorisation of Mbar (the model's own: sparse L^T D L in generated models), and
        // every solve below goes through it.
        let f = self.factor_reduced_mass(&terms.mbar)?;
        let solve = |b: &SVector<T, NV>| self.solve_reduced_mass(&f, b);
        let nudot = solve(&(terms.bbar * tau - terms.bias));
        let p = self.reduced_dynamics_partials(q, nu, &nudot, tau);
        let out = ForwardDerivatives {
            nudot,
            dnudot_dq: -solve_columns(&p.dr_dq, solve),
            dnudot_dnu: -solve_columns(&p.dr_dnu, solve),
            dnudot_dtau: solve_columns(&terms.bbar, solve),
            dqd_dq: p.dqd_dq,
        };
        let finite = out.nudot.iter().all(|x| x.is_finite())
            && out.dnudot_dq.iter().all(|x| x.is_finite())
            && out.dnudot_dnu.iter().all(|x| x.is_finite())
            && out.dnudot_dtau.iter().all(|x| x.is_finite())
            && out.dqd_dq.iter().all(|x| x.is_finite());
        finite.then_some(out)
    }
}

/// X (NV x C) with Mbar X = B, column by column through `solve` (x = Mbar^-1 b).
fn solve_columns<T: RealField + Copy, const NV: usize, const C: usize>(
    b: &SMatrix<T, NV, C>,
    solve: impl Fn(&SVector<T, NV>) -> SVector<T, NV>,
) -> SMatrix<T, NV, C> {
    let mut x = SMatrix::<T, NV, C>::zeros();
    for j in 0..C {
        x.set_column(j, &solve(&b.column(j).into_owned()));
    }
    x
}

/// The Jacobian d g / d x (R x N) by central differences, column j from x_j +- h_j with
/// h_j = step (1 + |x_j|); step = eps^(1/3) balances truncation (h^2) against rounding (eps / h).
fn central_differences<T: RealField + Copy, const N: usize, const R: usize>(
    x: &SVector<T, N>,
    step: T,
    g: impl Fn(&SVector<T, N>) -> SVector<T, R>,
) -> SMatrix<T, R, N> {
    let mut jac = SMatrix::<T, R, N>::zeros();
    for j in 0..N {
        let h = step * (T::one() + x[j].abs());
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        // The step actually taken (x_j + h rounded), so the quotient is consistent.
        let taken = plus[j] - minus[j];
        jac.set_column(j, &((g(&plus) - g(&minus)) / taken));
    }
    jac
}
