//! The non-function items of a generated module: constants, `Params`, `Model` and its `Dynamics` impl.

use super::print::format_number;
use super::shared::gen_error;
use crate::Error;
use crate::derive::Derived;
use crate::expr::Node;
use crate::expr::emit::f64_lit;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// The constants, `Params`, and `Model` with its `Dynamics` impl.
pub(crate) fn items(
    d: &Derived,
    coords: &[String],
    vels: &[String],
    inputs: &[String],
    nk: usize,
) -> Result<TokenStream, Error> {
    let nk = Literal::usize_unsuffixed(nk);
    let [nq, nv, nu, nc] =
        [d.q.len(), d.nu.len(), inputs.len(), d.a.rows].map(Literal::usize_unsuffixed);
    let name = &d.robot.name;
    let g = &d.geometry;
    let (l, ax, ay, sr, sl) = (
        f64_lit(g.axle_half_length),
        f64_lit(g.axle_offset[0]),
        f64_lit(g.axle_offset[1]),
        f64_lit(g.wheel_signs[0]),
        f64_lit(g.wheel_signs[1]),
    );
    let gravity = f64_lit(d.robot.gravity);
    let forward_methods = super::forward::impl_methods();

    let (params_struct, params_impls) = params(d);
    let arm_joints = super::meta::emit_arm_joints(d);
    let params_by_name = super::meta::emit_params_by_name(d);
    let radius = match d.arena.node(g.wheel_radius) {
        Node::Num(bits) => {
            let v = f64_lit(f64::from_bits(bits));
            quote!(nalgebra::convert::<f64, T>(#v))
        }
        Node::Sym(_) => {
            let field = d
                .params
                .iter()
                .find(|p| p.symbol == g.wheel_radius)
                .map(|p| p.field.clone());
            let Some(field) = field else {
                return Err(gen_error(
                    d,
                    "wheel radius",
                    "the radius symbol is not a parameter".to_owned(),
                ));
            };
            let f = Ident::new(&field, Span::call_site());
            quote!(self.params.#f)
        }
        _ => {
            return Err(gen_error(
                d,
                "wheel radius",
                "the radius is neither a parameter nor a constant".to_owned(),
            ));
        }
    };
    let radius_doc = match d.arena.node(g.wheel_radius) {
        Node::Num(_) => " Wheel radius r, m (a constant of this numeric model).".to_owned(),
        _ => " Wheel radius r, m (the parameter of the same name).".to_owned(),
    };
    Ok(quote! {
        /// Module name of the robot.
        pub const NAME: &str = #name;
        /// Number of coordinates q = (x, y, theta, q_r).
        pub const NQ: usize = #nq;
        /// Number of independent velocities nu = (v, omega, qdot_r).
        pub const NV: usize = #nv;
        /// Number of inputs tau = (tau_R, tau_L, tau_r).
        pub const NU: usize = #nu;
        /// Number of nonholonomic constraints (rows of A).
        pub const NC: usize = #nc;
        /// Names of q: "x", "y", "theta", then the arm joint names.
        pub const COORDINATES: [&str; NQ] = [#(#coords),*];
        /// Names of nu: "v", "omega", then the arm joint names.
        pub const VELOCITIES: [&str; NV] = [#(#vels),*];
        /// Names of tau: right wheel joint, left wheel joint, then the arm joint names.
        pub const INPUTS: [&str; NU] = [#(#inputs),*];
        /// Wheel spin signs (s_R, s_L): phidot_R = s_R (v + l omega) / r, phidot_L = s_L (v - l omega) / r.
        pub const WHEEL_SIGNS: [f64; 2] = [#sr, #sl];
        /// Half the distance between the wheel centres l, m.
        pub const AXLE_HALF_LENGTH: f64 = #l;
        /// Axle midpoint a = (a_x, a_y) in the base frame, m (the paper's d is -a_x).
        pub const AXLE_OFFSET: [f64; 2] = [#ax, #ay];
        /// Gravitational acceleration along -z, m/s^2.
        pub const GRAVITY: f64 = #gravity;
        #arm_joints

        #params_struct
        #params_impls
        #params_by_name

        /// Number of parameter polynomials in [`Coefficients`].
        pub const NK: usize = #nk;
        /// The parameter polynomials K_i(p) of the functions emitted as sums of K_i times a
        /// state monomial ([`coefficients`]).
        pub type Coefficients<T> = nalgebra::SVector<T, NK>;

        /// The robot's model: its parameters and the coefficients computed from them once;
        /// implements [`Dynamics`].
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Model<T> {
            params: Params<T>,
            k: Coefficients<T>,
        }

        impl<T: RealField + Copy> Model<T> {
            /// A model with the given parameters (computes their [`coefficients`]).
            pub fn new(params: Params<T>) -> Self {
                Model { params, k: coefficients(&params) }
            }
            /// The parameters every function of the model reads.
            pub fn params(&self) -> &Params<T> {
                &self.params
            }
            /// The coefficients computed from the parameters.
            pub fn coefficients(&self) -> &Coefficients<T> {
                &self.k
            }
        }

        impl Default for Model<f64> {
            /// The model with the description's parameter values.
            fn default() -> Self {
                Model::new(Params::default())
            }
        }

        impl<T: RealField + Copy> Dynamics<T, NQ, NV, NU, NC> for Model<T> {
            const NAME: &'static str = NAME;
            const COORDINATES: [&'static str; NQ] = COORDINATES;
            const VELOCITIES: [&'static str; NV] = VELOCITIES;
            const INPUTS: [&'static str; NU] = INPUTS;
            const ARM_JOINTS: &'static [crate::ArmJoint] = &ARM_JOINTS;
            const WHEEL_JOINTS: [crate::ArmJoint; 2] = WHEEL_JOINTS;
            const PARAM_NAMES: &'static [&'static str] = &Params::<T>::NAMES;
            #[doc = #radius_doc]
            fn wheel_radius(&self) -> T {
                #radius
            }
            fn axle_half_length(&self) -> T {
                nalgebra::convert(AXLE_HALF_LENGTH)
            }
            fn axle_offset(&self) -> [T; 2] {
                [nalgebra::convert(AXLE_OFFSET[0]), nalgebra::convert(AXLE_OFFSET[1])]
            }
            fn wheel_signs(&self) -> [T; 2] {
                [nalgebra::convert(WHEEL_SIGNS[0]), nalgebra::convert(WHEEL_SIGNS[1])]
            }
            fn mass_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NQ> {
                mass_matrix(&self.params, &self.k, q)
            }
            fn coriolis_matrix(&self, q: &SVector<T, NQ>, qd: &SVector<T, NQ>) -> SMatrix<T, NQ, NQ> {
                coriolis_matrix(&self.params, &self.k, q, qd)
            }
            fn gravity_vector(&self, q: &SVector<T, NQ>) -> SVector<T, NQ> {
                gravity_vector(&self.params, &self.k, q)
            }
            fn constraint_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NC, NQ> {
                constraint_matrix(&self.params, &self.k, q)
            }
            fn null_space(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NV> {
                null_space(&self.params, &self.k, q)
            }
            fn input_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NQ, NU> {
                input_matrix(&self.params, &self.k, q)
            }
            fn reduced_mass_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NV> {
                reduced_mass_matrix(&self.params, &self.k, q)
            }
            fn reduced_coriolis_matrix(&self, q: &SVector<T, NQ>, nu: &SVector<T, NV>) -> SMatrix<T, NV, NV> {
                reduced_coriolis_matrix(&self.params, &self.k, q, nu)
            }
            fn reduced_gravity_vector(&self, q: &SVector<T, NQ>) -> SVector<T, NV> {
                reduced_gravity_vector(&self.params, &self.k, q)
            }
            fn reduced_input_matrix(&self, q: &SVector<T, NQ>) -> SMatrix<T, NV, NU> {
                reduced_input_matrix(&self.params, &self.k, q)
            }
            fn reduced_dynamics(
                &self,
                q: &SVector<T, NQ>,
                nu: &SVector<T, NV>,
            ) -> crate::ReducedTerms<T, NQ, NV, NU> {
                let (mbar, cbar, gbar, bbar, s) = reduced_dynamics(&self.params, &self.k, q, nu);
                crate::ReducedTerms { mbar, cbar, gbar, bbar, s }
            }
            fn bias(&self, q: &SVector<T, NQ>, qd: &SVector<T, NQ>) -> SVector<T, NQ> {
                bias(&self.params, &self.k, q, qd)
            }
            fn reduced_bias(&self, q: &SVector<T, NQ>, nu: &SVector<T, NV>) -> SVector<T, NV> {
                reduced_bias(&self.params, &self.k, q, nu)
            }
            fn reduced_forward_terms(
                &self,
                q: &SVector<T, NQ>,
                nu: &SVector<T, NV>,
            ) -> crate::ForwardTerms<T, NQ, NV, NU> {
                reduced_forward_terms(&self.params, &self.k, q, nu)
            }
            fn forward_trig_mask(&self) -> [bool; NQ] {
                FORWARD_TRIG
            }
            fn forward_trig(&self, q: &SVector<T, NQ>) -> [(T, T); NQ] {
                forward_trig(q)
            }
            fn reduced_forward_terms_trig(
                &self,
                sc: &[(T, T); NQ],
                q: &SVector<T, NQ>,
                nu: &SVector<T, NV>,
            ) -> crate::ForwardTerms<T, NQ, NV, NU> {
                reduced_forward_terms_trig(sc, &self.params, &self.k, q, nu)
            }
            fn reduced_dynamics_partials(
                &self,
                q: &SVector<T, NQ>,
                nu: &SVector<T, NV>,
                a: &SVector<T, NV>,
                tau: &SVector<T, NU>,
            ) -> crate::ResidualPartials<T, NQ, NV> {
                let (dr_dq, dr_dnu, dqd_dq) = reduced_dynamics_partials(&self.params, &self.k, q, nu, a, tau);
                crate::ResidualPartials { dr_dq, dr_dnu, dqd_dq }
            }
            #forward_methods
        }
    })
}

/// `Params<T>` with one documented field per parameter, `Default` and `cast`.
/// A numeric model has no parameters; its `Params` then only carries the scalar type.
fn params(d: &Derived) -> (TokenStream, TokenStream) {
    if d.params.is_empty() {
        let s = quote! {
            /// Parameters of the model: none, every number is baked into this numeric model.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct Params<T> {
                _scalar: core::marker::PhantomData<T>,
            }
        };
        let i = quote! {
            impl Default for Params<f64> {
                fn default() -> Self {
                    Params { _scalar: core::marker::PhantomData }
                }
            }
            impl Params<f64> {
                /// The same parameters in another scalar type.
                pub fn cast<U: RealField + Copy>(&self) -> Params<U> {
                    Params { _scalar: core::marker::PhantomData }
                }
            }
        };
        return (s, i);
    }
    let fields: Vec<Ident> = d
        .params
        .iter()
        .map(|p| Ident::new(&p.field, Span::call_site()))
        .collect();
    let docs: Vec<String> = d
        .params
        .iter()
        .map(|p| {
            format!(
                " {} (default {}).",
                p.doc.trim_end_matches('.'),
                format_number(p.default)
            )
        })
        .collect();
    let defaults: Vec<TokenStream> = d.params.iter().map(|p| f64_lit(p.default)).collect();
    let s = quote! {
        /// Physical parameters of the model; `Params::default()` holds the description's values.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Params<T> {
            #(
                #[doc = #docs]
                pub #fields: T,
            )*
        }
    };
    let i = quote! {
        impl Default for Params<f64> {
            /// The description's values.
            fn default() -> Self {
                Params { #(#fields: #defaults),* }
            }
        }
        impl Params<f64> {
            /// The same parameters in another scalar type (e.g. f32 for a microcontroller).
            pub fn cast<U: RealField + Copy>(&self) -> Params<U> {
                Params { #(#fields: nalgebra::convert(self.#fields)),* }
            }
        }
    };
    (s, i)
}
