//! Colours, the embedded font and image sizes.

use std::sync::OnceLock;

use plotters::style::{FontStyle, RGBColor, register_font};

use crate::error::{PlotError, Result};

/// Font family every text element uses. The embedded DejaVu Sans is
/// registered under this name (and under `"DejaVu Sans"`), so text layout
/// and PNG glyphs do not depend on the fonts of the machine.
pub const FONT_FAMILY: &str = "sans-serif";

/// The embedded font file (DejaVu Sans, see `assets/DejaVuSans-LICENSE.txt`).
pub(crate) static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// `tau_s` as figure text: a Greek tau with a subscript s (U+03C4 U+209B,
/// both in the embedded font), never the literal `tau_s`.
pub const TAU_S: &str = "\u{3c4}\u{209b}";

/// Family name of the embedded font.
pub(crate) const EMBEDDED_FONT_NAME: &str = "DejaVu Sans";

/// Registers the embedded font with plotters once per process, under
/// [`FONT_FAMILY`] and `"DejaVu Sans"`. Other crates drawing with plotters
/// call it too, so that their text does not depend on the machine's fonts.
pub fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let a = register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok();
        let b = register_font(EMBEDDED_FONT_NAME, FontStyle::Normal, FONT_BYTES).is_ok();
        a && b
    });
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// Colours of levels N = 1, 2, ...: the Okabe-Ito colour-blind-safe set
/// (without its orange, kept for ICP-at-touchdown points, and its black),
/// then four of Paul Tol's "muted" colours. They repeat after ten levels.
pub const LEVEL_PALETTE: [(u8, u8, u8); 10] = [
    (0, 114, 178),   // 1: blue
    (0, 158, 115),   // 2: bluish green
    (204, 121, 167), // 3: reddish purple
    (86, 180, 233),  // 4: sky blue
    (213, 94, 0),    // 5: vermillion
    (240, 228, 66),  // 6: yellow
    (51, 34, 136),   // 7: indigo
    (136, 34, 85),   // 8: wine
    (153, 153, 51),  // 9: olive
    (68, 170, 153),  // 10: teal
];

/// RGB colour of level `n` (1-based; `n = 0` gets the colour of level 1).
pub fn level_rgb(n: u32) -> (u8, u8, u8) {
    let i = (n.max(1) - 1) as usize % LEVEL_PALETTE.len();
    LEVEL_PALETTE[i]
}

/// Orange of ICP-at-touchdown points (Okabe-Ito orange, paper Fig. 5).
pub const TOUCHDOWN_RGB: (u8, u8, u8) = (230, 159, 0);
/// Colour of the chosen CoP (crimson; E3).
pub const CHOSEN_COP_RGB: (u8, u8, u8) = (220, 20, 60);
/// Outline of the CoP choices in the support foot (E1): dark grey, seen on
/// the grey foot and on the white legend.
pub const COP_CHOICE_RGB: (u8, u8, u8) = (40, 40, 40);
/// Colours of the model series in the basin-growth figure: Okabe-Ito
/// black, orange, sky blue, bluish green, vermillion, then blue, reddish
/// purple and yellow.
pub const SERIES_PALETTE: [(u8, u8, u8); 8] = [
    (0, 0, 0),
    (230, 159, 0),
    (86, 180, 233),
    (0, 158, 115),
    (213, 94, 0),
    (0, 114, 178),
    (204, 121, 167),
    (240, 228, 66),
];
/// Fill of the support foot disk.
pub const SUPPORT_FOOT_RGB: (u8, u8, u8) = (128, 128, 128);
/// Colour of balanced cells in the basin map (level 0: the ICP inside the
/// support sole, model.md section 11): Paul Tol's muted "sand", apart
/// from the foot's grey drawn over the sole and from the level colours.
pub const BALANCED_RGB: (u8, u8, u8) = (221, 204, 119);
/// Fill of the admissible landing fan.
pub const FAN_FILL_RGB: (u8, u8, u8) = (244, 244, 244);
/// Colour of not-capturable cells in the basin map.
pub const NOT_CAPTURABLE_RGB: (u8, u8, u8) = (215, 215, 215);
/// Background.
pub const BACKGROUND_RGB: (u8, u8, u8) = (255, 255, 255);

pub(crate) fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Size of a rendered figure in pixels (SVG user units or PNG pixels).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Size {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
}

impl Size {
    /// Smallest accepted width, px.
    pub const MIN_WIDTH: u32 = 320;
    /// Smallest accepted height, px.
    pub const MIN_HEIGHT: u32 = 240;
    /// Largest accepted width or height, px.
    pub const MAX_SIDE: u32 = 4096;

    /// A size of `width x height` pixels.
    pub const fn new(width: u32, height: u32) -> Self {
        Size { width, height }
    }

    /// Checks the size against the accepted range.
    pub fn validate(self) -> Result<()> {
        let bad = |reason: String| PlotError::InvalidSize {
            width: self.width,
            height: self.height,
            reason,
        };
        if self.width < Self::MIN_WIDTH || self.height < Self::MIN_HEIGHT {
            return Err(bad(format!(
                "must be at least {}x{}",
                Self::MIN_WIDTH,
                Self::MIN_HEIGHT
            )));
        }
        if self.width > Self::MAX_SIDE || self.height > Self::MAX_SIDE {
            return Err(bad(format!(
                "width and height must be at most {}",
                Self::MAX_SIDE
            )));
        }
        Ok(())
    }
}

/// `WIDTHxHEIGHT`, e.g. `960x720` (the command line's form).
impl std::fmt::Display for Size {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

impl Default for Size {
    /// 960 x 720 px.
    fn default() -> Self {
        Size::new(960, 720)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_is_distinct_and_cycles() {
        for (i, a) in LEVEL_PALETTE.iter().enumerate() {
            for b in &LEVEL_PALETTE[i + 1..] {
                assert_ne!(a, b);
            }
            assert_ne!(*a, TOUCHDOWN_RGB);
            assert_ne!(*a, SUPPORT_FOOT_RGB);
            assert_ne!(*a, NOT_CAPTURABLE_RGB);
            assert_ne!(*a, CHOSEN_COP_RGB);
        }
        for (i, a) in SERIES_PALETTE.iter().enumerate() {
            for b in &SERIES_PALETTE[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert_eq!(level_rgb(1), LEVEL_PALETTE[0]);
        assert_eq!(level_rgb(11), LEVEL_PALETTE[0]);
        assert_eq!(level_rgb(0), LEVEL_PALETTE[0]);
    }

    #[test]
    fn sizes_are_checked() {
        assert!(Size::default().validate().is_ok());
        assert!(Size::new(10, 10).validate().is_err());
        assert!(Size::new(5000, 600).validate().is_err());
    }

    #[test]
    fn font_registers() {
        ensure_font().unwrap();
        ensure_font().unwrap();
    }
}
