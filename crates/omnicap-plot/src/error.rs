//! The one error type of `omnicap-plot`.

use omnicap_core::CoreError;

/// Everything that can go wrong while building or rendering a figure.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum PlotError {
    /// The requested image size is outside what the renderer accepts.
    #[error("invalid figure size {width}x{height}: {reason}")]
    InvalidSize {
        /// Requested width, px.
        width: u32,
        /// Requested height, px.
        height: u32,
        /// What is wrong with it.
        reason: String,
    },
    /// A field of the figure data is out of range (non-finite, wrong length, ...).
    #[error("invalid figure data: `{field}` {reason}")]
    InvalidData {
        /// The offending field, e.g. `geometry.foot_radius_m`.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The embedded font could not be registered with plotters.
    #[error("the embedded DejaVu Sans font could not be registered")]
    Font,
    /// The drawing backend reported an error.
    #[error("drawing failed: {0}")]
    Drawing(String),
    /// An SVG document could not be parsed for rasterizing.
    #[error("SVG could not be parsed for rasterizing: {0}")]
    Svg(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// An error of the core crate (e.g. a level table that does not fit the grid).
    #[error(transparent)]
    Core(#[from] CoreError),
}

impl PlotError {
    pub(crate) fn data(field: &'static str, reason: impl Into<String>) -> Self {
        PlotError::InvalidData {
            field,
            reason: reason.into(),
        }
    }
}

/// Result with [`PlotError`].
pub type Result<T, E = PlotError> = std::result::Result<T, E>;

/// Maps any displayable backend error into [`PlotError::Drawing`].
pub(crate) trait DrawResult<T> {
    fn drawing(self) -> Result<T>;
}

impl<T, E: std::fmt::Display> DrawResult<T> for std::result::Result<T, E> {
    fn drawing(self) -> Result<T> {
        self.map_err(|e| PlotError::Drawing(e.to_string()))
    }
}
