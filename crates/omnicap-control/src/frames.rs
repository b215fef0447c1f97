//! Frames (model.md section 1): which foot supports, the support frame with
//! its left-support mirror, and the situation the controller is told in
//! world coordinates.

use std::str::FromStr;

/// Which foot supports the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// Right foot on the ground; the left foot swings (on the +y side).
    Right,
    /// Left foot on the ground; the right foot swings (on the -y side).
    Left,
}

impl Side {
    /// The other foot.
    pub fn other(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }
    /// Lower-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

impl FromStr for Side {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "right" => Ok(Side::Right),
            "left" => Ok(Side::Left),
            other => Err(format!("expected \"right\" or \"left\", got {other:?}")),
        }
    }
}

/// A point in world xy, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldPoint(pub [f64; 2]);
/// A displacement (velocity, offset) in world xy: transforms without the
/// frame's translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldVector(pub [f64; 2]);
/// A point in the support frame, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPoint(pub [f64; 2]);
/// A displacement in the support frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportVector(pub [f64; 2]);

macro_rules! xy_conversions {
    ($($t:ident),*) => {$(
        impl From<[f64; 2]> for $t {
            #[inline]
            fn from(xy: [f64; 2]) -> Self {
                $t(xy)
            }
        }
        impl From<$t> for [f64; 2] {
            #[inline]
            fn from(p: $t) -> Self {
                p.0
            }
        }
        /// Coordinate `i`: 0 = x, 1 = y.
        impl std::ops::Index<usize> for $t {
            type Output = f64;
            #[inline]
            fn index(&self, i: usize) -> &f64 {
                &self.0[i]
            }
        }
        impl std::ops::IndexMut<usize> for $t {
            #[inline]
            fn index_mut(&mut self, i: usize) -> &mut f64 {
                &mut self.0[i]
            }
        }
    )*};
}
xy_conversions!(WorldPoint, WorldVector, SupportPoint, SupportVector);

impl WorldPoint {
    /// The displacement from `origin` to this point, `self - origin`.
    #[inline]
    pub fn offset_from(self, origin: WorldPoint) -> WorldVector {
        WorldVector([self.0[0] - origin.0[0], self.0[1] - origin.0[1]])
    }
    /// This point moved by `v`.
    #[inline]
    pub fn moved_by(self, v: WorldVector) -> WorldPoint {
        WorldPoint([self.0[0] + v.0[0], self.0[1] + v.0[1]])
    }
}

/// The support frame of model.md section 1: origin at the support foot, x
/// forward, y mirrored for left support so that the swing foot is on +y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportFrame {
    /// Support foot centre in world xy, m.
    pub origin_world: [f64; 2],
    /// Which foot supports.
    pub side: Side,
}

impl SupportFrame {
    /// World xy to support-frame xy.
    #[inline]
    pub fn support_from_world(&self, p: [f64; 2]) -> [f64; 2] {
        let d = [p[0] - self.origin_world[0], p[1] - self.origin_world[1]];
        match self.side {
            Side::Right => d,
            Side::Left => [d[0], -d[1]],
        }
    }
    /// Support-frame xy to world xy.
    #[inline]
    pub fn world_from_support(&self, p: [f64; 2]) -> [f64; 2] {
        let d = match self.side {
            Side::Right => p,
            Side::Left => [p[0], -p[1]],
        };
        [d[0] + self.origin_world[0], d[1] + self.origin_world[1]]
    }
    /// A vector (not a point) from world to support frame.
    #[inline]
    pub fn support_from_world_vector(&self, v: [f64; 2]) -> [f64; 2] {
        match self.side {
            Side::Right => v,
            Side::Left => [v[0], -v[1]],
        }
    }

    /// The frame's origin as a typed world point.
    #[inline]
    pub fn origin(&self) -> WorldPoint {
        WorldPoint(self.origin_world)
    }
    /// A world point in the support frame: translate, then mirror.
    #[inline]
    pub fn point_to_support(&self, p: WorldPoint) -> SupportPoint {
        SupportPoint(self.support_from_world(p.0))
    }
    /// A world vector in the support frame: mirror only.
    #[inline]
    pub fn vector_to_support(&self, v: WorldVector) -> SupportVector {
        SupportVector(self.support_from_world_vector(v.0))
    }
    /// A support-frame point in world xy: mirror, then translate.
    #[inline]
    pub fn point_to_world(&self, p: SupportPoint) -> WorldPoint {
        WorldPoint(self.world_from_support(p.0))
    }
}

/// What the controller is told each cycle, all in world xy: positions are
/// [`WorldPoint`]s, the velocity a [`WorldVector`] (it transforms to the
/// support frame without the translation). Each converts from `[f64; 2]`:
///
/// ```
/// use omnicap_control::{Side, Situation};
/// let s = Situation {
///     com_world: [0.0, 0.0].into(),
///     com_vel_world: [-0.26, -0.14].into(),
///     support_side: Side::Right,
///     support_world: [0.0, 0.0].into(),
///     swing_world: [0.0, 0.1].into(),
///     reference_world: [0.0, 0.1].into(),
/// };
/// assert_eq!(s.swing_world[1], 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Situation {
    /// CoM position, m.
    pub com_world: WorldPoint,
    /// CoM velocity, m/s.
    pub com_vel_world: WorldVector,
    /// Support foot side.
    pub support_side: Side,
    /// Support foot centre, m.
    pub support_world: WorldPoint,
    /// Swing foot position, m.
    pub swing_world: WorldPoint,
    /// The footstep planner's reference landing position, m.
    pub reference_world: WorldPoint,
}

impl Situation {
    /// The support frame of this situation.
    pub fn frame(&self) -> SupportFrame {
        SupportFrame {
            origin_world: self.support_world.0,
            side: self.support_side,
        }
    }

    /// The first input the controller refuses, by field name: a coordinate
    /// that is not finite, or a position farther than
    /// [`MAX_WORLD_COORD_M`] from the world origin (there one ulp exceeds
    /// 1e-10 m, and the state relative to the foot could not be
    /// represented). Velocities may be any finite value. `None`: all valid.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let fields = [
            ("com_world", self.com_world.0, MAX_WORLD_COORD_M),
            ("com_vel_world", self.com_vel_world.0, f64::INFINITY),
            ("support_world", self.support_world.0, MAX_WORLD_COORD_M),
            ("swing_world", self.swing_world.0, MAX_WORLD_COORD_M),
            ("reference_world", self.reference_world.0, MAX_WORLD_COORD_M),
        ];
        fields
            .iter()
            .find(|(_, v, limit)| !v.iter().all(|c| c.is_finite() && c.abs() <= *limit))
            .map(|(name, _, _)| *name)
    }
}

/// Largest world coordinate of a position the controller accepts, m
/// ([`Situation::invalid_field`]): 1000 km, where one ulp is 1.2e-10 m.
pub const MAX_WORLD_COORD_M: f64 = 1e6;

#[cfg(test)]
mod tests {
    use super::*;

    /// A point and a vector transform differently (the translation), and a
    /// point goes back where it came from.
    #[test]
    fn points_translate_vectors_do_not() {
        for side in [Side::Right, Side::Left] {
            let f = SupportFrame {
                origin_world: [1.5, -2.0],
                side,
            };
            let p = WorldPoint([2.0, -1.0]);
            let v = p.offset_from(f.origin());
            let sgn = if side == Side::Right { 1.0 } else { -1.0 };
            assert_eq!(f.point_to_support(p), SupportPoint([0.5, sgn * 1.0]));
            assert_eq!(f.vector_to_support(v), SupportVector([0.5, sgn * 1.0]));
            assert_eq!(
                f.vector_to_support(WorldVector(p.0)),
                SupportVector([2.0, -sgn])
            );
            assert_eq!(f.point_to_world(f.point_to_support(p)), p);
            assert_eq!(f.origin().moved_by(v), p);
        }
    }

    /// `[f64; 2]` converts both ways, and indexing reads and writes x, y.
    #[test]
    fn typed_points_convert_from_and_to_arrays() {
        let mut p: WorldPoint = [1.0, -2.0].into();
        assert_eq!(p, WorldPoint([1.0, -2.0]));
        assert_eq!((p[0], p[1]), (1.0, -2.0));
        p[1] = 3.0;
        assert_eq!(<[f64; 2]>::from(p), [1.0, 3.0]);
        let v: WorldVector = [0.5, 0.25].into();
        assert_eq!(v.0, [0.5, 0.25]);
        let s = Situation {
            com_world: [0.0, 0.0].into(),
            com_vel_world: v,
            support_side: Side::Left,
            support_world: [2.0, 1.0].into(),
            swing_world: p,
            reference_world: [f64::NAN, 0.0].into(),
        };
        assert_eq!(s.frame().origin_world, [2.0, 1.0]);
        assert_eq!(s.invalid_field(), Some("reference_world"));
    }
}
