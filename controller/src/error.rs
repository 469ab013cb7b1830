//! Errors reported when a controller is built from an invalid configuration or model.

/// Why [`crate::Controller::new`] refused a configuration or a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The model's dimensions do not fit the controller (NQ = 3 + NA, NV = NU = 2 + NA).
    #[error("model {model}: dimensions NQ={nq}, NV={nv}, NU={nu} do not match NA={na} arm joints")]
    Dimensions {
        model: &'static str,
        nq: usize,
        nv: usize,
        nu: usize,
        na: usize,
    },
    /// A configuration field is not finite or out of its range.
    #[error("config field {field}: {problem}")]
    Config {
        field: &'static str,
        problem: &'static str,
    },
    /// A network's input vector or hidden units exceed the capacity NI, NH of the controller's type.
    #[error(
        "config field {field}: {inputs} inputs and {hidden} hidden units do not fit the network's \
         capacity of {input_capacity} inputs and {hidden_capacity} hidden units (the controller's \
         type parameters NI and NH)"
    )]
    NetworkSize {
        field: &'static str,
        inputs: usize,
        hidden: usize,
        input_capacity: usize,
        hidden_capacity: usize,
    },
    /// The model's reduced input matrix does not have the structure the torque mapping needs.
    #[error("model {model}: reduced input matrix {problem}")]
    InputMatrix {
        model: &'static str,
        problem: &'static str,
    },
}
