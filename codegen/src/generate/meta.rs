//! The description's metadata a generated module carries for its users: the arm and wheel joints
//! (kind and limits) and access to the parameters by name.
//!
//! A simulator or a controller configured from a scenario file names joints and parameters as
//! strings; these items let it do so for any generated robot without a hand-written table per
//! robot, and a renamed field cannot silently stop an override from applying.

use crate::derive::Derived;
use crate::description::{Joint, JointKind};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// A finite bound as an exact `f64` literal, an absent one as the matching infinity.
fn bound(x: f64) -> TokenStream {
    if x == f64::INFINITY {
        quote!(f64::INFINITY)
    } else if x == f64::NEG_INFINITY {
        quote!(f64::NEG_INFINITY)
    } else {
        crate::expr::emit::f64_lit(x)
    }
}

/// The limits of one arm joint as emitted: (lower, upper, effort, velocity).
///
/// A continuous joint has no position bounds. A URDF `<limit>` whose range is empty
/// (lower >= upper, as the attributes' defaults of 0 give) states no position bound, and a
/// non-positive effort or velocity (the defaults again) states no bound on that quantity:
/// both become infinite rather than limits that would forbid every motion.
pub(crate) fn joint_limits(joint: &Joint) -> [f64; 4] {
    let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
    let Some(l) = joint.limit else {
        return [ninf, inf, inf, inf];
    };
    let positional = joint.kind != JointKind::Continuous && l.lower < l.upper;
    let (lower, upper) = if positional {
        (l.lower, l.upper)
    } else {
        (ninf, inf)
    };
    let positive = |x: f64| if x > 0.0 { x } else { inf };
    [lower, upper, positive(l.effort), positive(l.velocity)]
}

/// One `crate::ArmJoint { .. }` literal: the joint's name, kind and `limits`
/// (lower, upper, effort, velocity).
fn emit_joint(joint: &Joint, limits: [f64; 4]) -> TokenStream {
    let name = &joint.name;
    let kind = match joint.kind {
        JointKind::Revolute => quote!(crate::JointKind::Revolute),
        JointKind::Continuous => quote!(crate::JointKind::Continuous),
        JointKind::Prismatic => quote!(crate::JointKind::Prismatic),
    };
    let [lower, upper, effort, velocity] = limits.map(bound);
    quote! {
        crate::ArmJoint {
            name: #name,
            kind: #kind,
            lower: #lower,
            upper: #upper,
            effort: #effort,
            velocity: #velocity,
        }
    }
}

/// `NA` and `ARM_JOINTS: [ArmJoint; NA]`, one entry per arm coordinate in coordinate order, and
/// `WHEEL_JOINTS: [ArmJoint; 2]`, the driven wheels (right, left).
///
/// A wheel's position bounds are always infinite (a URDF may declare a wheel `revolute` with a
/// range, but a driven wheel turns without end); its effort and velocity limits are the URDF's,
/// the rated torque and speed of the wheel's drive that a controller and a simulator honour.
pub(crate) fn emit_arm_joints(d: &Derived) -> TokenStream {
    let robot = &d.robot;
    let na = Literal::usize_unsuffixed(robot.arm_joints.len());
    let entries = robot.arm_joints.iter().map(|&k| {
        let j = &robot.joints[k];
        emit_joint(j, joint_limits(j))
    });
    let wheels = [robot.right_wheel, robot.left_wheel].map(|k| {
        let j = &robot.joints[k];
        let [_, _, effort, velocity] = joint_limits(j);
        emit_joint(j, [f64::NEG_INFINITY, f64::INFINITY, effort, velocity])
    });
    let [right, left] = wheels;
    quote! {
        /// Number of arm coordinates q_r (NQ - 3).
        pub const NA: usize = #na;
        /// The arm coordinates in order, with their kind and the description's limits
        /// (infinite where it gives none).
        pub const ARM_JOINTS: [crate::ArmJoint; NA] = [#(#entries),*];
        /// The driven wheels' joints (right, left), with the description's effort (N m) and
        /// velocity (rad/s) limits (infinite where it gives none; no position bounds).
        pub const WHEEL_JOINTS: [crate::ArmJoint; 2] = [#right, #left];
    }
}

/// `NP`, `Params::NAMES`, `Params::get` and `Params::get_mut`: the parameters by name.
pub(crate) fn emit_params_by_name(d: &Derived) -> TokenStream {
    let np = Literal::usize_unsuffixed(d.params.len());
    let names: Vec<&str> = d.params.iter().map(|p| p.field.as_str()).collect();
    let fields: Vec<Ident> = names
        .iter()
        .map(|n| Ident::new(n, Span::call_site()))
        .collect();
    // A numeric model has no fields: the accessors still exist, so code that sets parameters by
    // name compiles against every robot and learns at run time that there is nothing to set.
    let (get, get_mut) = if fields.is_empty() {
        (quote!(None), quote!(None))
    } else {
        (
            quote! {
                match name {
                    #(#names => Some(self.#fields),)*
                    _ => None,
                }
            },
            quote! {
                match name {
                    #(#names => Some(&mut self.#fields),)*
                    _ => None,
                }
            },
        )
    };
    let unused = fields.is_empty().then(|| quote!(let _ = name;));
    quote! {
        /// Number of parameters (fields of [`Params`]); 0 for a numeric model.
        pub const NP: usize = #np;

        impl<T: Copy> Params<T> {
            /// The parameter names, in declaration order.
            pub const NAMES: [&'static str; NP] = [#(#names),*];
            /// The parameter called `name`, or `None` if the model has no such parameter.
            pub fn get(&self, name: &str) -> Option<T> {
                #unused
                #get
            }
            /// A mutable reference to the parameter called `name`, or `None` if the model has
            /// no such parameter.
            pub fn get_mut(&mut self, name: &str) -> Option<&mut T> {
                #unused
                #get_mut
            }
        }
    }
}
