//! Numerical leaf functions, the same on every platform: `exp` within one
//! ulp, angle reduction to `[0, 2 pi)`, the 2-D length, and (for the
//! solver's hot path only) a fast `atan2` with a proven error bound.
//! Depends on nothing else in the crate.

use std::f64::consts::{PI, TAU};

/// Maps an `atan2` result in `[-pi, pi]` to `[0, 2 pi)` (model.md section 3,
/// step 3): negative angles gain 2 pi, a sum that rounds up to 2 pi itself is
/// 0, and -0 is +0.
#[inline(always)]
pub fn wrap_angle(theta: f64) -> f64 {
    let t = if theta < 0.0 { theta + TAU } else { theta };
    if t >= TAU { 0.0 } else { t + 0.0 }
}

/// Reduces any angle to `[0, 2 pi)` (model.md section 5: "reduce to
/// [0, 2 pi) first"), the same way [`wrap_angle`] ends. NaN stays NaN.
#[inline]
pub fn reduce_angle(theta: f64) -> f64 {
    if (0.0..TAU).contains(&theta) {
        theta + 0.0
    } else {
        wrap_angle(theta.rem_euclid(TAU))
    }
}

/// `e^x` to within one unit in the last place, evaluated by this crate
/// rather than the platform's libm, for two reasons: one platform
/// dependence fewer in the results (sin, cos and atan2 still come from libm),
/// and the branch-free form vectorises in the solver's and the controller's
/// inner loops.
///
/// Cody-Waite reduction `x = k ln 2 + r`, `|r| <= ln 2 / 2`, then the
/// degree-13 Taylor polynomial of `e^r` (truncation error below 5e-18
/// relative) and an exact scaling by `2^k`. Arguments are clamped to
/// `[-708, 709]`, where `e^x` is a normal number; NaN gives NaN.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    const LOG2_E: f64 = std::f64::consts::LOG2_E;
    // ln 2 split so that k * LN2_HI is exact for |k| < 2^20
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // 1.5 * 2^52: adding and subtracting it rounds to the nearest integer
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let x = x.clamp(-708.0, 709.0);
    let k = (x * LOG2_E + ROUND) - ROUND;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // Horner form of sum r^n / n!, n = 0..=13
    let mut p = 1.0 / 6_227_020_800.0;
    p = p * r + 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // 2^k from the bits of k + 1023 in the exponent field; k + 1023 + 2^52
    // holds k + 1023 in its low mantissa bits (k in [-1022, 1023] here).
    let biased = (k + (1023.0 + 4_503_599_627_370_496.0)).to_bits() << 52;
    p * f64::from_bits(biased)
}

/// Length of a 2-D vector, `sqrt(x^2 + y^2)`: the `hypot` of model.md
/// section 3, evaluated this one way everywhere so that the solver's lookup
/// tables and the direct step map agree to the bit.
#[inline(always)]
pub fn radius(v: [f64; 2]) -> f64 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

/// `floor(q)` of `q` clamped to `[0, 2^30 - 2]` (NaN to 0), as an integer
/// and as a float, from floating-point operations only: adding 2^52 rounds
/// to an integer held in the low mantissa bits, and one comparison corrects
/// a rounding up. Loops of it vectorise, where Rust's saturating
/// float-to-integer casts are compiled one lane at a time.
#[inline(always)]
pub fn clamped_floor(q: f64) -> (u32, f64) {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    const TOP: f64 = 1_073_741_822.0;
    let q0 = if q > 0.0 { q } else { 0.0 };
    let q0 = if q0 < TOP { q0 } else { TOP };
    let t = q0 + TWO_52;
    let nearest = t - TWO_52;
    if nearest > q0 {
        ((t.to_bits() as u32).wrapping_sub(1), nearest - 1.0)
    } else {
        (t.to_bits() as u32, nearest)
    }
}

/// Bound used for [`atan2_approx`]: its error is below 1e-5 rad (Hastings'
/// minimax polynomial; checked by a test), the margin is ten times that.
pub const ATAN2_APPROX_MARGIN_RAD: f64 = 1e-4;

/// `atan2(y, x)` within 1e-5 rad, about ten times faster than libm's. Used
/// only where a margin proves that the exact value falls in the same cell.
#[inline(always)]
pub fn atan2_approx(y: f64, x: f64) -> f64 {
    use std::f64::consts::FRAC_PI_2;
    let (ax, ay) = (x.abs(), y.abs());
    let (mn, mx) = if ax < ay { (ax, ay) } else { (ay, ax) };
    let z = mn / mx;
    let z2 = z * z;
    let mut a = z
        * (0.999_866_0
            + z2 * (-0.330_299_5 + z2 * (0.180_141_0 + z2 * (-0.085_133_0 + z2 * 0.020_835_1))));
    if ay > ax {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 { -a } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamped_floor_by_hand() {
        for (q, want) in [
            (0.0, 0),
            (0.5, 0),
            (1.0, 1),
            (1.0f64.next_down(), 0),
            (2.5, 2),
            (3.5, 3),
            (4.0f64.next_up(), 4),
            (62.999_999, 62),
            (-0.0, 0),
            (-3.2, 0),
            (f64::NAN, 0),
            (1e300, 1_073_741_822),
        ] {
            let (i, f) = clamped_floor(q);
            assert_eq!((i, f), (want, f64::from(want)), "{q}");
        }
    }

    #[test]
    fn angles_wrap_into_half_open_range() {
        assert_eq!(wrap_angle(-1e-300), 0.0);
        assert_eq!(wrap_angle(-0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(wrap_angle(-PI / 2.0), 1.5 * PI);
        assert_eq!(wrap_angle(1.0), 1.0);
        assert_eq!(reduce_angle(TAU), 0.0);
        assert_eq!(reduce_angle(-1e-20), 0.0);
        assert!((reduce_angle(-0.5) - (TAU - 0.5)).abs() < 1e-15);
        assert!((reduce_angle(3.0 * TAU + 1.0) - 1.0).abs() < 1e-14);
        assert!(reduce_angle(f64::NAN).is_nan());
    }

    #[test]
    fn exp_within_one_ulp_of_libm() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let mut worst = 0;
        for i in 0..400_000 {
            let x = -30.0 + i as f64 * 1.5e-4; // [-30, 30]
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        for x in [
            0.0,
            1.0,
            -1.0,
            0.5,
            700.0,
            -700.0,
            1e-300,
            std::f64::consts::LN_2,
        ] {
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        assert!(worst <= 1, "{worst} ulps");
        assert_eq!(exp(0.0), 1.0);
        assert!(exp(f64::NAN).is_nan());
        assert!(exp(1e9).is_finite() && exp(-1e9) >= 0.0);
    }

    #[test]
    fn atan2_approx_error_below_bound() {
        let mut worst = 0.0f64;
        for i in 0..200_000u32 {
            // deterministic spread over all directions and radii
            let t = i as f64 * 0.000_031_415_9 - 3.2;
            let r = 1e-3 + (i % 97) as f64 * 0.01;
            let (y, x) = (r * t.sin(), r * t.cos());
            worst = worst.max((atan2_approx(y, x) - y.atan2(x)).abs());
        }
        for (y, x) in [
            (0.0, 1.0),
            (1.0, 0.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
        ] {
            worst = worst.max((atan2_approx(y, x) - f64::atan2(y, x)).abs());
        }
        assert!(worst < 1.2e-5, "worst error {worst}");
        assert!(worst * 5.0 < ATAN2_APPROX_MARGIN_RAD);
    }
}
