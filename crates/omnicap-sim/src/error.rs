//! The one error type of `omnicap-sim`.

/// Everything that can go wrong in a simulation, a scenario file or a figure.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SimError {
    /// A simulation option (`SimOptions`, `SweepOptions`, `CheckOptions`,
    /// a stepper's parameter) or scenario field is out of range.
    #[error("invalid `{field}`: {reason}")]
    InvalidOption {
        /// The field, e.g. `impulse[0].mass_kg`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A scenario file is not valid TOML or has unknown keys.
    #[error("scenario file: {0}")]
    Parse(String),
    /// Building a controller failed.
    #[error(transparent)]
    Control(#[from] omnicap_control::ControlError),
    /// Rendering a figure failed.
    #[error("plot: {0}")]
    Plot(String),
}

impl SimError {
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        SimError::InvalidOption {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Result with [`SimError`].
pub type Result<T, E = SimError> = std::result::Result<T, E>;
