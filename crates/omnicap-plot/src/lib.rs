//! # omnicap-plot
//!
//! Figures of omnicap, rendered headless to SVG (a `String`) and PNG (bytes),
//! with an embedded font so that the output does not depend on the machine:
//!
//! * [`RegionFigure`]: the N-step capture regions of one state (paper Fig. 4);
//! * [`ConventionalFigure`]: the conventional, constant-step-time regions of
//!   model.md section 8 (paper Fig. 5);
//! * [`BasinFigure`]: a polar heat map of the stored level over
//!   `(r_cp, theta_cp)` at one swing-foot grid point;
//! * [`RegionComparison`]: the capture regions of one state under several
//!   models side by side (the paper's beside the extended model's E1 / E2,
//!   same axes and colours), with each model's chosen CoP in the support
//!   foot ([`ChosenStep`], [`RegionFigure::cop_choices`]);
//! * [`BasinGrowthFigure`]: how the basin grows with each extension, |P_N|
//!   over N, one curve per model.
//!
//! Curves of equal values (two models with the same |P_N|, two controllers
//! recovering the same pushes) are found from the data ([`coincidences`])
//! and drawn as complementary dashes ([`Stripes`]), so that none hides
//! another; the legends say which coincide. The swing-foot cross is drawn
//! above every other mark, on a white rim, with a hollow centre that keeps a
//! marker at the swing foot itself visible.
//!
//! Every figure is plain data: build it by hand or from a solved level
//! table, then call `to_svg` or `to_png`. The same data always gives the same
//! bytes. All drawing is in the support frame, metres on both axes, with
//! equal aspect.
//!
//! ```
//! use omnicap_core::{Config, Problem, Solve, State};
//! use omnicap_plot::{RegionFigure, Size};
//! let mut config = Config::nao_paper();
//! config.analysis.grid = 6;
//! let problem = Problem::new(&config).unwrap();
//! let basin = Solve::new(&problem).run().unwrap();
//! let state = State::new(0.06, 1.2, 0.15, 1.8);
//! let figure = RegionFigure::from_table(&problem, basin.levels(), &state, "Case 1").unwrap();
//! let svg = figure.to_svg(Size::default()).unwrap();
//! assert!(svg.contains("<svg"));
//! ```

mod basin;
mod compare;
mod conventional;
mod error;
mod geometry;
mod growth;
mod overlap;
mod region;
mod render;
mod style;

pub use basin::BasinFigure;
pub use compare::{MAX_PANELS, RegionComparison, RegionPanel};
pub use conventional::ConventionalFigure;
pub use error::{PlotError, Result};
pub use geometry::Geometry;
pub use growth::{BasinGrowthFigure, GrowthSeries};
pub use overlap::{
    Coincidence, SAME_VALUE_REL, Stripes, coincidences, coinciding_groups, join_wrapped,
    same_value, sector_offsets, stripe_swatch,
};
pub use region::{ChosenStep, RegionFigure};
pub use render::{dashed_ring_px, encode_png_rgb, svg_to_png};
pub use style::{
    BACKGROUND_RGB, BALANCED_RGB, CHOSEN_COP_RGB, COP_CHOICE_RGB, FAN_FILL_RGB, FONT_FAMILY,
    LEVEL_PALETTE, NOT_CAPTURABLE_RGB, SERIES_PALETTE, SUPPORT_FOOT_RGB, Size, TAU_S,
    TOUCHDOWN_RGB, ensure_font, level_rgb,
};
