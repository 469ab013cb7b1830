//! Building a controller: the checks of the configuration and the model, and the construction,
//! by value ([`Controller::new`]) or in a caller's storage ([`Controller::new_in`]) so that a
//! microcontroller keeps a single copy of the state (no stack temporaries of the networks).

use super::Controller;
use super::estimator::Estimator;
use super::fault_state::FaultState;
use super::network_input::InputPlan;
use super::torque::wheel_block;
use crate::config::Config;
use crate::hardware::Commands;
use crate::nn::Rvfl;
use crate::odometry::WheelGeometry;
use crate::pose_fix::PoseHistory;
use crate::reference::Reference;
use crate::{Error, lit};
use core::mem::MaybeUninit;
use model::Dynamics;
use nalgebra::{RealField, SVector};

/// The struct literal of a controller's initial state from `$model` and `$config` (both networks
/// zero), shared by [`Controller::blank`] and [`Controller::blank_in`].
macro_rules! initial_state {
    ($model:ident, $config:ident) => {{
        let model = $model;
        let config = $config;
        let geometry = WheelGeometry {
            radius: model.wheel_radius(),
            half_axle: model.axle_half_length(),
            signs: model.wheel_signs(),
            counts_per_turn: config.estimator.counts_per_turn,
        };
        Self {
            reference: Reference::new(config.reference),
            est: Estimator::new(geometry, &config),
            e_c_prev: None,
            e_c_dot: [T::zero(); 2],
            nn_vehicle: Rvfl::zeroed(),
            nn_arm: Rvfl::zeroed(),
            input_plans: [
                InputPlan::new::<NA>(&config.nn_vehicle.inputs),
                InputPlan::new::<NA>(&config.nn_arm.inputs),
            ],
            fault: FaultState::new(),
            hold_q: SVector::zeros(),
            law_ran: false,
            safe_commands: Commands {
                wheel_duty: [T::zero(); 2],
                arm_effort: [T::zero(); NA],
            },
            ramp: (0, 0),
            law_commands: Commands {
                wheel_duty: [T::zero(); 2],
                arm_effort: [T::zero(); NA],
            },
            held: 0,
            streak: 0,
            hold_steps: super::periods(config.faults.hold_time, config.period),
            resume_steps: super::periods(config.faults.resume_time, config.period),
            e_bound: crate::monitor::ultimate_bound(&config.gains, &config.monitor),
            residual: super::arm_residual::ArmResidual::new(),
            history: PoseHistory::new(PoseHistory::stride_for(
                config.estimator.pose_fix_max_latency,
                config.period,
            )),
            model,
            cfg: config,
        }
    }};
}

impl<
    T,
    D,
    const NQ: usize,
    const NV: usize,
    const NU: usize,
    const NC: usize,
    const NA: usize,
    const NI: usize,
    const NH: usize,
> Controller<T, D, NQ, NV, NU, NC, NA, NI, NH>
where
    T: RealField + Copy,
    D: Dynamics<T, NQ, NV, NU, NC>,
{
    /// Builds a controller after [`Self::check`]ing the configuration and the model.
    pub fn new(model: D, config: Config<T, NA>) -> Result<Self, Error> {
        Self::check(&model, &config)?;
        let mut c = Self::blank(model, config);
        c.draw_networks();
        Ok(c)
    }

    /// [`Self::new`] written into `slot` (a static, say) rather than returned: the state is
    /// assembled in the slot and the networks are drawn there, so that no copy of it is made on the
    /// stack (a firmware's RAM is the state once plus the stack of one control step). Returns the
    /// controller in the slot, or the error of [`Self::check`] with the slot left as it was.
    /// Whatever the slot held before is overwritten without being dropped. Out of line: `slot` is
    /// then a reference the compiler knows nothing else touches, which is what lets it build the
    /// state straight into it.
    #[inline(never)]
    pub fn new_in(
        slot: &mut MaybeUninit<Self>,
        model: D,
        config: Config<T, NA>,
    ) -> Result<&mut Self, Error> {
        Self::check(&model, &config)?;
        let c = Self::blank_in(slot, model, config);
        c.draw_networks();
        Ok(c)
    }

    /// Checks the configuration, the dimensions (NQ = 3 + NA, NV = NU = 2 + NA), the networks' sizes
    /// against NI and NH, and the structure of the model's reduced input matrix
    /// Bbar = [[Bbar_v, 0], [0, I]] (wheel block 2 x 2 non-singular, arm block the identity) at a few
    /// configurations.
    pub fn check(model: &D, config: &Config<T, NA>) -> Result<(), Error> {
        if NQ != NA + 3 || NV != NA + 2 || NU != NA + 2 {
            return Err(Error::Dimensions {
                model: D::NAME,
                nq: NQ,
                nv: NV,
                nu: NU,
                na: NA,
            });
        }
        config.validate()?;
        config.nn_vehicle.check_fits("nn_vehicle", NA, NI, NH)?;
        config.nn_arm.check_fits("nn_arm", NA, NI, NH)?;
        let geometry_ok = [model.wheel_radius(), model.axle_half_length()]
            .iter()
            .all(|x| x.is_finite() && *x > T::zero());
        if !geometry_ok {
            return Err(Error::InputMatrix {
                model: D::NAME,
                problem: "needs a positive wheel radius and axle half length",
            });
        }
        for k in 0..3 {
            let q = SVector::<T, NQ>::from_fn(|i, _| lit::<T>(0.37 * (k * (i + 1)) as f64));
            let b = model.reduced_input_matrix(&q);
            let scale = b.amax().max(T::one());
            let tol = scale * lit(1e-6);
            for i in 0..NV {
                for j in 0..NU {
                    let want = if i >= 2 && j >= 2 {
                        if i == j { T::one() } else { T::zero() }
                    } else if (i < 2) != (j < 2) {
                        T::zero()
                    } else {
                        continue;
                    };
                    if b.get((i, j)).is_none_or(|x| (*x - want).abs() > tol) {
                        return Err(Error::InputMatrix {
                            model: D::NAME,
                            problem: "is not blockdiag(Bbar_v, I)",
                        });
                    }
                }
            }
            if wheel_block::<T, NV, NU>(&b).is_none() {
                return Err(Error::InputMatrix {
                    model: D::NAME,
                    problem: "wheel block is singular",
                });
            }
        }
        Ok(())
    }

    /// The controller's initial state with both networks still zero (drawn by
    /// [`Self::draw_networks`] where the state lies), by value for [`Self::new`].
    fn blank(model: D, config: Config<T, NA>) -> Self {
        initial_state!(model, config)
    }

    /// [`Self::blank`] written into `slot`. Out of line, and the state written by this function
    /// itself: the compiler then assembles it in the slot, where a value returned to
    /// [`Self::new_in`] and written from there went through a stack temporary the size of the
    /// whole state (5.3 KB for the paper robot in f32, measured by the firmware's stack paint).
    #[inline(never)]
    fn blank_in(slot: &mut MaybeUninit<Self>, model: D, config: Config<T, NA>) -> &mut Self {
        slot.write(initial_state!(model, config))
    }

    /// Draws both networks' first layers from the configuration, in place.
    fn draw_networks(&mut self) {
        let cfg = &self.cfg;
        self.nn_vehicle
            .init(&cfg.nn_vehicle, cfg.nn_vehicle.input_len(NA));
        self.nn_arm.init(&cfg.nn_arm, cfg.nn_arm.input_len(NA));
    }
}
