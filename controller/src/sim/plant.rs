//! The plant: reduced constrained dynamics of a generated model, fixed-step RK4, Karnopp friction.
//!
//! State (q, phi, nu): q the NQ coordinates, phi = (phi_R, phi_L) the wheel spin angles (integrated only
//! for the encoders; the dynamics do not depend on them), nu the NV independent velocities. The equations
//! (docs/design.md, "The constrained model"):
//!
//! - qdot = S(q) nu, so the nonholonomic constraint A(q) qdot = A S nu = 0 holds by construction;
//! - phidot = (w_R, w_L), the first two rows of w = Bbar(q)^T nu: by virtual work the input-joint rates are
//!   w = E^T T S nu = Bbar^T nu (right wheel, left wheel, arm joints);
//! - Mbar(q) nudot = Bbar(q) (tau - f) - Cbar(q, nu) nu - Gbar(q) - taubar_d(t).
//!
//! Friction f (NU) acts on w. Sticking coordinates K get the force that keeps wdot_K = 0: with
//! P = Mbar^-1 and A_w = Bbar^T P Bbar (the inverse inertia seen by the joints), row i of
//! A_w f = Bbar^T P (Bbar tau - h) for i in K, f_i = slip law for i not in K (h = Cbar nu + Gbar + taubar_d).
//! That system needs P b_k only for the stuck coordinates k and is solved by a fixed-size Cholesky
//! factorisation (identity off K), so a step allocates nothing.
//!
//! Every stage of the RK4 step is the model's forward dynamics nudot = Mbar^-1 (Bbar (tau - f) - h) taken
//! in its generated parts, because the friction f needs them in between: the fused terms
//! (`reduced_forward_terms`), the sparse factorisation Mbar = L^T D L (`factor_reduced_mass`) and its
//! solve (`solve_reduced_mass`), and the products with Bbar over its structural nonzeros
//! (`reduced_input_map` and its transpose). The stuck-block solve reuses the same factor.

use super::disturbance::Disturbance;
use super::error::Error;
use super::friction::{Friction, SlipMode};
use super::joint_stops::Stops;
use model::{Dynamics, MassFactor};
use nalgebra::{SMatrix, SVector};

/// The plant's state at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState<const NQ: usize, const NV: usize> {
    /// Simulation time, s.
    pub time: f64,
    /// Coordinates q = (x, y, theta, q_r), NQ.
    pub q: SVector<f64, NQ>,
    /// Wheel spin angles (phi_R, phi_L) about each wheel joint's own axis, rad.
    pub wheel_angles: [f64; 2],
    /// Independent velocities nu = (v, omega, qdot_r), NV.
    pub nu: SVector<f64, NV>,
}

/// Time derivative of the state, and the friction used to compute it.
#[derive(Clone, Copy, Debug)]
struct Rate<const NQ: usize, const NV: usize, const NU: usize> {
    qd: SVector<f64, NQ>,
    phid: [f64; 2],
    nud: SVector<f64, NV>,
    friction: SVector<f64, NU>,
}

/// The model terms at one state, shared by the friction logic and the derivative.
///
/// The helpers that build and read them (`terms`, `rate`, `rate_from`, `friction_forces`,
/// `holding_forces`) are `#[inline(always)]`: inlined into `step`, the terms stay in registers
/// instead of being copied between calls (a 100 s run took about 5 % less time in an
/// interleaved comparison).
#[derive(Clone, Copy, Debug)]
struct Terms<const NQ: usize, const NV: usize, const NU: usize> {
    /// Mbar = L^T D L.
    factor: MassFactor<f64, NV>,
    bbar: SMatrix<f64, NV, NU>,
    /// h = Cbar nu + Gbar + taubar_d.
    h: SVector<f64, NV>,
    /// qdot = S(q) nu at the state the terms are of.
    qd: SVector<f64, NQ>,
}

/// Integrates the reduced dynamics of `D` ("true" parameters) under joint torques tau.
#[derive(Clone, Debug)]
pub struct Plant<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize> {
    /// The model with the plant's true parameters.
    pub model: D,
    state: PlantState<NQ, NV>,
    friction: Friction<NU>,
    /// `friction.params[i].is_active()` for every coordinate, and whether any is: fixed with the
    /// friction model and read several times per RK4 stage.
    active: [bool; NU],
    any_active: bool,
    modes: [SlipMode; NU],
    disturbance: Disturbance<NV>,
    /// Whether the disturbance is nonzero anywhere: without one, the RK4 stages skip evaluating it.
    disturbed: bool,
    last_friction: SVector<f64, NU>,
    /// The arm's end stops (`joint_stops.rs`), fixed by the model's type.
    stops: Stops<NU>,
}

impl<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize> Plant<D, NQ, NV, NU, NC>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    /// A plant at rest at q0 (wheel angles zero), without friction or disturbance.
    ///
    /// Fails when NU != NV (the stick-slip solve needs one friction coordinate per velocity) or
    /// NQ != NV + 1 (one nonholonomic constraint, as docs/design.md's S(q)).
    pub fn new(model: D, q0: SVector<f64, NQ>) -> Result<Self, Error> {
        if NU != NV || NQ != NV + 1 || NV < 2 {
            return Err(Error::Dimensions {
                model: D::NAME,
                problem: format!(
                    "the plant needs NU = NV = NQ - 1 >= 2, got NQ = {NQ}, NV = {NV}, NU = {NU}"
                ),
            });
        }
        let state = PlantState {
            time: 0.0,
            q: q0,
            wheel_angles: [0.0; 2],
            nu: SVector::zeros(),
        };
        Ok(Self {
            model,
            state,
            friction: Friction::none(),
            active: [false; NU],
            any_active: false,
            modes: [SlipMode::Stick; NU],
            disturbance: Disturbance::none(),
            disturbed: false,
            last_friction: SVector::zeros(),
            stops: Stops::of::<D, NQ, NV, NC>(),
        })
    }

    /// Sets the friction model.
    pub fn with_friction(mut self, friction: Friction<NU>) -> Self {
        self.active = core::array::from_fn(|i| friction.params[i].is_active());
        self.any_active = self.active.contains(&true);
        self.friction = friction;
        self
    }

    /// Sets the disturbance taubar_d(t).
    pub fn with_disturbance(mut self, disturbance: Disturbance<NV>) -> Self {
        self.disturbed = disturbance.bound().iter().any(|a| *a != 0.0);
        self.disturbance = disturbance;
        self
    }

    /// Sets the independent velocities (e.g. an initial condition).
    pub fn set_velocity(&mut self, nu: SVector<f64, NV>) {
        self.state.nu = nu;
    }

    /// Replaces the whole state (time, q, wheel angles, nu).
    pub fn set_state(&mut self, state: PlantState<NQ, NV>) {
        self.state = state;
    }

    /// The current state.
    pub fn state(&self) -> &PlantState<NQ, NV> {
        &self.state
    }

    /// The friction (NU, joint units) applied at the start of the last step.
    pub fn friction_output(&self) -> SVector<f64, NU> {
        self.last_friction
    }

    /// The stick-slip mode of every friction coordinate.
    pub fn modes(&self) -> [SlipMode; NU] {
        self.modes
    }

    /// Joint rates w = Bbar(q)^T nu (NU): wheel spin rates about their joint axes, then arm joint rates.
    pub fn joint_rates(&self) -> SVector<f64, NU> {
        let bbar = self.model.reduced_input_matrix(&self.state.q);
        self.model
            .reduced_input_map_transpose(&bbar, &self.state.nu)
    }

    /// Kinetic energy 1/2 nu^T Mbar(q) nu, J.
    pub fn kinetic_energy(&self) -> f64 {
        let m = self.model.reduced_mass_matrix(&self.state.q);
        0.5 * (self.state.nu.transpose() * m * self.state.nu)[(0, 0)]
    }

    /// The constraint residual A(q) qdot with qdot = S(q) nu (NC), which must vanish to rounding.
    pub fn constraint_residual(&self) -> SVector<f64, NC> {
        let q = &self.state.q;
        self.model.constraint_matrix(q) * (self.model.null_space(q) * self.state.nu)
    }

    /// Whether coordinate i has friction and is held by it (stick mode). The mode is tested first:
    /// it is one comparison and usually decides.
    fn sticks(&self, i: usize) -> bool {
        self.modes[i] == SlipMode::Stick && self.active[i]
    }

    /// Friction forces at the current modes: slip law on sliding coordinates, the holding force
    /// clamped to +-breakaway on sticking ones.
    #[inline(always)]
    fn friction_forces(
        &self,
        bbar: &SMatrix<f64, NV, NU>,
        factor: &MassFactor<f64, NV>,
        tau: &SVector<f64, NU>,
        h: &SVector<f64, NV>,
        w: &SVector<f64, NU>,
    ) -> SVector<f64, NU> {
        let mut f = self.holding_forces(bbar, factor, tau, h, w);
        for i in 0..NU {
            if self.sticks(i) {
                let b = self.friction.params[i].breakaway();
                f[i] = f[i].clamp(-b, b);
            }
        }
        f
    }

    /// bias + taubar_d(t), NV. Without a disturbance the zero vector's add is made as it was, + 0
    /// (which turns -0 into +0), but without calling out for the zeros.
    #[inline(always)]
    fn disturbed_bias(&self, t: f64, bias: &SVector<f64, NV>) -> SVector<f64, NV> {
        if self.disturbed {
            bias + self.disturbance_at(t)
        } else {
            bias.add_scalar(0.0)
        }
    }

    /// taubar_d(t), NV. Kept out of line: `terms` then keeps the shape it has with a plain call, and
    /// the stages copy no more than they did (the disturbance inlined cost three memcpys of the
    /// terms per step on big13).
    #[inline(never)]
    fn disturbance_at(&self, t: f64) -> SVector<f64, NV> {
        self.disturbance.at(t)
    }

    /// Mbar = L^T D L at time t, or the error naming the time when a pivot is not positive and finite.
    #[inline(always)]
    fn factor_at(&self, t: f64, mbar: &SMatrix<f64, NV, NV>) -> Result<MassFactor<f64, NV>, Error> {
        self.model.factor_reduced_mass(mbar).ok_or_else(|| Error::Plant {
            time: t,
            problem: "reduced mass matrix is not positive definite (a pivot of Mbar = L^T D L is not positive and finite)".into(),
        })
    }

    /// (sin, cos) of an RK4 stage's angles q = q0 + d from the step's first stage's `sc0` by
    /// [`model::trig::rotate`] when every angle's increment d_i is within its range (a 1 kHz step's
    /// increments are below 0.01 rad), otherwise evaluated at q. The rotation takes a short chain of
    /// multiply-adds where the evaluation reduces each angle and runs two polynomials on the step's
    /// critical path, three times a step (fig5's 100 s nn run: 118.5 -> 107.5 ms, medians of 40
    /// interleaved runs, BENCHMARKS.md). Lanes that are not angles are rotated too (branch-free) but
    /// never read.
    #[inline(always)]
    fn stage_trig(
        &self,
        sc0: &[(f64, f64); NQ],
        d: &SVector<f64, NQ>,
        q: &SVector<f64, NQ>,
    ) -> [(f64, f64); NQ] {
        let mask = self.model.forward_trig_mask();
        if (0..NQ).all(|i| !mask[i] || d[i].abs() <= model::trig::ROTATE_RANGE) {
            core::array::from_fn(|i| model::trig::rotate(sc0[i], d[i]))
        } else {
            self.model.forward_trig(q)
        }
    }

    /// Mbar (factored as L^T D L), Bbar, h = Cbar nu + Gbar + taubar_d and qdot = S nu at (t, q, nu).
    #[inline(always)]
    fn terms(
        &self,
        t: f64,
        sc: &[(f64, f64); NQ],
        q: &SVector<f64, NQ>,
        nu: &SVector<f64, NV>,
    ) -> Result<Terms<NQ, NV, NU>, Error> {
        // One fused call for exactly what the step reads (the plant's hot path): Mbar, the bias
        // Cbar nu + Gbar contracted with nu when generated (Cbar is never formed), Bbar and S nu,
        // with the angles' sines and cosines `sc` given.
        let r = self.model.reduced_forward_terms_trig(sc, q, nu);
        let factor = self.factor_at(t, &r.mbar)?;
        let h = self.disturbed_bias(t, &r.bias);
        Ok(Terms {
            factor,
            bbar: r.bbar,
            h,
            qd: r.qd,
        })
    }

    /// The state derivative at a state whose terms are `k`, under joint torques tau, modes held.
    #[inline(always)]
    fn rate_from(
        &self,
        k: &Terms<NQ, NV, NU>,
        nu: &SVector<f64, NV>,
        tau: &SVector<f64, NU>,
    ) -> Rate<NQ, NV, NU> {
        // Only the step with friction gathers its terms (the one without reads them in place).
        self.rate_of::<true>(&k.factor, &k.bbar, &k.h, &k.qd, nu, tau)
    }

    /// The state derivative from the terms at a state (Mbar's factor, Bbar, h and qdot = S nu), under
    /// joint torques tau, modes held: nudot = Mbar^-1 (Bbar (tau - friction) - h).
    ///
    /// `FRICTION` is whether any coordinate has friction (`any_active`), fixed at compile time for
    /// each of the step's two versions ([`Plant::step_driven`]). Without friction the forces are zero
    /// (no coordinate sticks or slips) and tau - 0 is tau to the bit, so that version has no friction
    /// logic and no subtraction; and, with no friction solve left to take the factor and Bbar by
    /// reference, it keeps them in registers instead of storing them for every stage.
    #[inline(always)]
    fn rate_of<const FRICTION: bool>(
        &self,
        factor: &MassFactor<f64, NV>,
        bbar: &SMatrix<f64, NV, NU>,
        h: &SVector<f64, NV>,
        qd: &SVector<f64, NQ>,
        nu: &SVector<f64, NV>,
        tau: &SVector<f64, NU>,
    ) -> Rate<NQ, NV, NU> {
        let m = &self.model;
        let w = m.reduced_input_map_transpose(bbar, nu);
        let (friction, net) = if FRICTION {
            let friction = self.friction_forces(bbar, factor, tau, h, &w);
            (friction, tau - friction)
        } else {
            (SVector::zeros(), *tau)
        };
        let nud = m.solve_reduced_mass(factor, &(m.reduced_input_map(bbar, &net) - h));
        Rate {
            qd: *qd,
            phid: [w[0], w[1]],
            nud,
            friction,
        }
    }

    /// The state derivative at (t, q, nu) under joint torques tau, with the friction modes held. The
    /// terms are read where the model returns them, never gathered into a [`Terms`]: the inner RK4
    /// stages would otherwise copy Bbar and the factor once more each.
    #[inline(always)]
    fn rate<const FRICTION: bool>(
        &self,
        t: f64,
        sc: &[(f64, f64); NQ],
        q: &SVector<f64, NQ>,
        nu: &SVector<f64, NV>,
        tau: &SVector<f64, NU>,
    ) -> Result<Rate<NQ, NV, NU>, Error> {
        let r = self.model.reduced_forward_terms_trig(sc, q, nu);
        let factor = self.factor_at(t, &r.mbar)?;
        let h = self.disturbed_bias(t, &r.bias);
        Ok(self.rate_of::<FRICTION>(&factor, &r.bbar, &h, &r.qd, nu, tau))
    }

    /// Decides the stick-slip modes at the start of a step (Karnopp): a coordinate inside the dead band,
    /// or one whose rate crossed zero during the last step, sticks if its holding force is within the
    /// breakaway level; otherwise it slips the way it moves, or, from rest inside the dead band, the way
    /// the holding force would have to resist.
    /// Returns whether a sticking coordinate still has a nonzero rate (it then needs projecting).
    fn update_modes(&mut self, tau: &SVector<f64, NU>, k: &Terms<NQ, NV, NU>) -> bool {
        let w = self
            .model
            .reduced_input_map_transpose(&k.bbar, &self.state.nu);
        for i in 0..NU {
            if !self.active[i] {
                continue;
            }
            // A sliding coordinate whose rate changed sign during the last step crossed zero inside it.
            let crossed = w[i] * self.modes[i].direction() < 0.0;
            let candidate = w[i].abs() < self.friction.dead_band || crossed;
            self.modes[i] = if candidate {
                SlipMode::Stick
            } else {
                SlipMode::slip_towards(w[i])
            };
        }
        // Release, one at a time, the stuck coordinate whose holding force most exceeds breakaway:
        // releasing one changes the forces the others need. With none stuck there is nothing to
        // release (and no holding force to solve for).
        let rounds = if (0..NU).any(|i| self.sticks(i)) {
            NU
        } else {
            0
        };
        for _ in 0..rounds {
            let raw = self.holding_forces(&k.bbar, &k.factor, tau, &k.h, &w);
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..NU {
                if self.sticks(i) {
                    let b = self.friction.params[i].breakaway();
                    let ratio = raw[i].abs() / b.max(f64::MIN_POSITIVE);
                    if ratio > 1.0 && worst.is_none_or(|(_, r)| ratio > r) {
                        worst = Some((i, ratio));
                    }
                }
            }
            match worst {
                // A coordinate at rest starts to slide where the force it needed to stay pushes it. One
                // that is moving (a zero crossing inside the last step leaves it moving the other way)
                // slides the way it moves: released towards that force instead, when the force opposes
                // the motion, its friction pushed it along (positive power), and every following step
                // found the rate against the mode, took that for a crossing, and released it so again,
                // until it stuck dead from a speed no friction could stop within a step.
                Some((i, _)) => {
                    let towards = if w[i].abs() < self.friction.dead_band {
                        raw[i]
                    } else {
                        w[i]
                    };
                    self.modes[i] = SlipMode::slip_towards(towards);
                }
                None => break,
            }
        }
        (0..NU).any(|i| self.sticks(i) && w[i] != 0.0)
    }

    /// Unclamped forces that hold the sticking coordinates at wdot = 0 (sliding ones: slip law).
    #[inline(always)]
    fn holding_forces(
        &self,
        bbar: &SMatrix<f64, NV, NU>,
        factor: &MassFactor<f64, NV>,
        tau: &SVector<f64, NU>,
        h: &SVector<f64, NV>,
        w: &SVector<f64, NU>,
    ) -> SVector<f64, NU> {
        let mut rhs = SVector::<f64, NU>::zeros();
        let mut stuck = [false; NU];
        for i in 0..NU {
            if self.active[i] {
                let p = &self.friction.params[i];
                match self.modes[i] {
                    SlipMode::Stick => stuck[i] = true,
                    m => rhs[i] = p.slip(w[i], m.direction()),
                }
            }
        }
        if !stuck.contains(&true) {
            return rhs;
        }
        // With J = Bbar^T, P = Mbar^-1 and A_w = J P J^T, the stuck rows K solve
        // A_KK f_K = [J P (Bbar tau - h)]_K - [A_w f_N]_K = [J P (Bbar (tau - f_N) - h)]_K, f_N the slip
        // forces (rhs, zero on K): one solve for the right-hand side, and P J_K^T only for the stuck
        // columns, instead of the whole NU x NU A_w (most steps have few stuck joints).
        let m = &self.model;
        let g = m.reduced_input_map_transpose(
            bbar,
            &m.solve_reduced_mass(factor, &(m.reduced_input_map(bbar, &(tau - rhs)) - h)),
        );
        let pjk = stuck_columns(m, bbar, factor, &stuck);
        solve_stuck(bbar, &pjk, &stuck, &g, &rhs).unwrap_or(rhs)
    }

    /// Projects the rates of the sticking coordinates to exactly zero with the impulse
    /// delta nu = P J_K^T lambda, J_K (nu + delta nu) = 0: the momentum-consistent velocity change
    /// static friction applies, so a stuck body cannot drift.
    fn project_stuck(&mut self) {
        if !(0..NU).any(|i| self.sticks(i)) {
            return;
        }
        let q = self.state.q;
        let Some(factor) = self.model.reduced_mass_factor(&q) else {
            return;
        };
        let bbar = self.model.reduced_input_matrix(&q);
        let j = bbar.transpose();
        let w = self
            .model
            .reduced_input_map_transpose(&bbar, &self.state.nu);
        let stuck: [bool; NU] = core::array::from_fn(|i| self.sticks(i));
        // lambda is zero off K, so P J^T lambda = sum over K of (P J_K^T) lambda_K.
        let pjk = stuck_columns(&self.model, &bbar, &factor, &stuck);
        if let Some(lambda) = solve_stuck(&bbar, &pjk, &stuck, &(-w), &SVector::zeros()) {
            let nu = self.state.nu + pjk * lambda;
            // Zero the stuck rates exactly and map back through nu = (J^T J)^-1 J^T w, so that a body at
            // rest keeps nu = 0 bit for bit instead of accumulating rounding-level creep.
            let mut w_new = self.model.reduced_input_map_transpose(&bbar, &nu);
            for (wi, s) in w_new.iter_mut().zip(stuck.iter()) {
                if *s {
                    *wi = 0.0;
                }
            }
            self.state.nu = match (bbar * j).cholesky() {
                Some(c) => c.solve(&(bbar * w_new)),
                None => nu,
            };
        }
    }

    /// Advances the plant by one RK4 step of length dt under constant joint torques tau (NU).
    ///
    /// Friction modes are decided once at the start of the step and held for its four stages; the
    /// holding forces of sticking coordinates are re-solved at every stage.
    pub fn step(&mut self, tau: &SVector<f64, NU>, dt: f64) -> Result<(), Error> {
        self.step_driven(dt, |_| *tau)
    }

    /// [`Plant::step`] under the joint torques `torque(w)` gives for the joint rates
    /// w = Bbar(q)^T nu at the start of the step (what a motor's back-EMF needs), held over the step.
    ///
    /// The rates come from the model terms the step's first stage uses anyway, so the model is
    /// evaluated four times per step, not five; and the terms stay local to the step (kept in the
    /// plant between a rate query and the step, they were stored and read back, about 100
    /// instructions a step).
    pub fn step_driven(
        &mut self,
        dt: f64,
        torque: impl FnOnce(&SVector<f64, NU>) -> SVector<f64, NU>,
    ) -> Result<(), Error> {
        if self.any_active {
            self.step_with::<true>(dt, torque)
        } else {
            self.step_with::<false>(dt, torque)
        }
    }

    /// [`Plant::step_driven`] with `FRICTION` = `any_active` (see [`Plant::rate_of`]).
    #[inline(always)]
    fn step_with<const FRICTION: bool>(
        &mut self,
        dt: f64,
        torque: impl FnOnce(&SVector<f64, NU>) -> SVector<f64, NU>,
    ) -> Result<(), Error> {
        let (t, nu) = (self.state.time, self.state.nu);
        // The angles' sines and cosines at the step's start; the later stages rotate them.
        let sc0 = self.model.forward_trig(&self.state.q);
        let (k1, tau) = if FRICTION {
            let mut k0 = self.terms(t, &sc0, &self.state.q, &nu)?;
            let tau = torque(&self.model.reduced_input_map_transpose(&k0.bbar, &nu));
            if self.update_modes(&tau, &k0) {
                self.project_stuck();
                k0 = self.terms(t, &sc0, &self.state.q, &self.state.nu)?;
            }
            // Only a coordinate with friction can stick (`sticks` is false for every one otherwise).
            if (0..NU).all(|i| self.sticks(i)) {
                // Every joint is held by static friction and Bbar^T is invertible, so nu = 0: the
                // robot stays exactly where it is; only the holding forces are recorded.
                self.last_friction = self.rate_from(&k0, &self.state.nu, &tau).friction;
                self.state.time += dt;
                return Ok(());
            }
            (self.rate_from(&k0, &self.state.nu, &tau), tau)
        } else {
            // Without friction the modes never change: the first stage's terms are read where the
            // model returns them, as in `rate`. Gathered into a `Terms` (which `update_modes` takes
            // by reference), they were copied into it, about 45 stores a step.
            let r = self
                .model
                .reduced_forward_terms_trig(&sc0, &self.state.q, &nu);
            let factor = self.factor_at(t, &r.mbar)?;
            let h = self.disturbed_bias(t, &r.bias);
            let tau = torque(&self.model.reduced_input_map_transpose(&r.bbar, &nu));
            (
                self.rate_of::<false>(&factor, &r.bbar, &h, &r.qd, &nu, &tau),
                tau,
            )
        };
        let tau = &tau;
        let s = self.state;
        let h2 = 0.5 * dt;
        // The three stages written out: folded into a closure or an inlined method they measured
        // 15 M and 1.5 M more instructions per fig5 nn run (callgrind, 880.9 M as written).
        let d2 = k1.qd * h2;
        let q2 = s.q + d2;
        let k2 = self.rate::<FRICTION>(
            s.time + h2,
            &self.stage_trig(&sc0, &d2, &q2),
            &q2,
            &(s.nu + k1.nud * h2),
            tau,
        )?;
        let d3 = k2.qd * h2;
        let q3 = s.q + d3;
        let k3 = self.rate::<FRICTION>(
            s.time + h2,
            &self.stage_trig(&sc0, &d3, &q3),
            &q3,
            &(s.nu + k2.nud * h2),
            tau,
        )?;
        let d4 = k3.qd * dt;
        let q4 = s.q + d4;
        let k4 = self.rate::<FRICTION>(
            s.time + dt,
            &self.stage_trig(&sc0, &d4, &q4),
            &q4,
            &(s.nu + k3.nud * dt),
            tau,
        )?;
        let w6 = dt / 6.0;
        self.state.q = s.q + (k1.qd + 2.0 * k2.qd + 2.0 * k3.qd + k4.qd) * w6;
        self.state.nu = s.nu + (k1.nud + 2.0 * k2.nud + 2.0 * k3.nud + k4.nud) * w6;
        // The arm's end stops (`joint_stops.rs`): untouched while every joint is inside its range.
        super::joint_stops::apply(
            &self.model,
            &self.stops,
            &mut self.state.q,
            &mut self.state.nu,
        );
        for i in 0..2 {
            if FRICTION && self.sticks(i) {
                continue; // a stuck wheel does not turn, whatever rounding says
            }
            self.state.wheel_angles[i] = s.wheel_angles[i]
                + (k1.phid[i] + 2.0 * k2.phid[i] + 2.0 * k3.phid[i] + k4.phid[i]) * w6;
        }
        self.state.time = s.time + dt;
        self.last_friction = k1.friction;
        if FRICTION {
            self.project_stuck();
        }
        if !all_finite(&self.state.q, &self.state.nu) {
            return Err(Error::Plant {
                time: self.state.time,
                problem: "state became non-finite".into(),
            });
        }
        Ok(())
    }
}

/// Whether every entry of q and nu is finite: x 0 is a zero for a finite x and NaN for an infinite or
/// NaN one, so the sum of the products is zero exactly when every entry is finite. One multiply and
/// one add per entry, without the branch per entry of testing each in turn.
#[inline(always)]
fn all_finite<const NQ: usize, const NV: usize>(
    q: &SVector<f64, NQ>,
    nu: &SVector<f64, NV>,
) -> bool {
    let z = q.iter().chain(nu.iter()).fold(0.0, |acc, x| acc + x * 0.0);
    z == 0.0
}

/// P J^T restricted to the stuck columns: column i is P b_i (b_i column i of Bbar, P = Mbar^-1) when
/// `stuck[i]`, zero otherwise, so that (P J^T x) = pjk x for any x that vanishes off the stuck set.
#[inline(always)]
fn stuck_columns<D, const NQ: usize, const NV: usize, const NU: usize, const NC: usize>(
    model: &D,
    bbar: &SMatrix<f64, NV, NU>,
    factor: &MassFactor<f64, NV>,
    stuck: &[bool; NU],
) -> SMatrix<f64, NV, NU>
where
    D: Dynamics<f64, NQ, NV, NU, NC>,
{
    let mut pjk = SMatrix::<f64, NV, NU>::zeros();
    for (i, _) in stuck.iter().enumerate().filter(|(_, s)| **s) {
        let c = model.solve_reduced_mass(factor, &bbar.column(i).into_owned());
        pjk.set_column(i, &c);
    }
    pjk
}

/// Solves A_KK x_K = r_K with x_j = fixed_j off the stuck set K, where A = J P J^T (J = Bbar^T) and
/// `pjk` = P J^T on the stuck columns ([`stuck_columns`]), so A_ik = b_i . (P b_k) for i, k in K.
/// A_KK is symmetric positive definite; it is gathered into the leading |K| x |K| block of a fixed-size
/// array and factored there (Cholesky, A_KK = L L^T), so the cost follows |K|, not NU, and nothing is
/// allocated. `r` must already hold r_K - A_KN fixed_N on K. None when A_KK is not positive definite.
fn solve_stuck<const NV: usize, const NU: usize>(
    bbar: &SMatrix<f64, NV, NU>,
    pjk: &SMatrix<f64, NV, NU>,
    stuck: &[bool; NU],
    r: &SVector<f64, NU>,
    fixed: &SVector<f64, NU>,
) -> Option<SVector<f64, NU>> {
    // idx[..n]: the stuck coordinates in order.
    let mut idx = [0usize; NU];
    let mut n = 0;
    for (i, s) in stuck.iter().enumerate() {
        if *s {
            idx[n] = i;
            n += 1;
        }
    }
    let mut l = [[0.0f64; NU]; NU];
    let mut y = [0.0f64; NU];
    for a in 0..n {
        // Row a of L from the lower triangle of A_KK (Cholesky-Banachiewicz), then forward substitution.
        for b in 0..=a {
            let mut v = bbar.column(idx[a]).dot(&pjk.column(idx[b]));
            for (x, z) in l[a][..b].iter().zip(&l[b][..b]) {
                v -= x * z;
            }
            if a == b {
                if v.is_nan() || v <= 0.0 {
                    return None;
                }
                l[a][a] = v.sqrt();
            } else {
                l[a][b] = v / l[b][b];
            }
        }
        let mut v = r[idx[a]];
        for (x, z) in l[a][..a].iter().zip(&y[..a]) {
            v -= x * z;
        }
        y[a] = v / l[a][a];
    }
    // Back substitution L^T x_K = y.
    let mut x = *fixed;
    for a in (0..n).rev() {
        let mut v = y[a];
        for (row, &i) in l[a + 1..n].iter().zip(&idx[a + 1..n]) {
            v -= row[a] * x[i];
        }
        x[idx[a]] = v / l[a][a];
    }
    Some(x)
}
