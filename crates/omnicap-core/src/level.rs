//! The values of the level table N(x) (model.md section 6.2): levels
//! `1..=MAX_LEVEL`, and `UNCAPTURABLE` for N = inf; and [`Level`], the one
//! home of every byte value a table may hold, the solver's working values
//! (`PENDING`, `DEAD`) included.
//!
//! At the bottom of the crate's chain (it uses nothing), so that the error
//! type can name the bounds without importing the problem that uses them.

/// Level value meaning "not capturable" (N = inf).
pub const UNCAPTURABLE: u8 = Level::UNCAPTURABLE.get();

/// Highest finite level the u8 table may hold.
pub const MAX_LEVEL: u8 = Level::MAX.get();

/// One entry of a level table, a byte:
///
/// - N in `1..=MAX_LEVEL`: the state is in P_N and not in P_{N-1};
/// - [`Level::UNCAPTURABLE`] (255): N = inf (in a solved table), or not
///   yet assigned (in the table between the levels of a solve that
///   recomputes the step map);
/// - in the working table of a solve over its code cache only:
///   `Level::PENDING` (254), not yet assigned, and `Level::DEAD` (255, the
///   same byte as `UNCAPTURABLE`), proven uncapturable. The solve turns
///   `PENDING` into `UNCAPTURABLE` before it returns.
///
/// The finite levels stay below the working values (a compile-time check),
/// so "a level above N" includes every sentinel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(transparent)]
pub struct Level(u8);

impl Level {
    /// The highest finite level, 250.
    pub const MAX: Level = Level(250);
    /// N = inf.
    pub const UNCAPTURABLE: Level = Level(u8::MAX);
    /// A state without a level yet, in a cached solve's working table.
    pub(crate) const PENDING: Level = Level(u8::MAX - 1);
    /// A state proven uncapturable in a cached solve's working table: the
    /// byte of [`Level::UNCAPTURABLE`], so that it needs no conversion.
    pub(crate) const DEAD: Level = Level::UNCAPTURABLE;

    /// The finite level `n`, or `None` outside `1..=MAX_LEVEL`.
    pub const fn finite(n: u8) -> Option<Level> {
        if n >= 1 && n <= Level::MAX.0 {
            Some(Level(n))
        } else {
            None
        }
    }

    /// A solved table's entry `byte` as a level: a finite level or
    /// [`Level::UNCAPTURABLE`]; `None` for any other byte (0, the values
    /// between `MAX_LEVEL` and `UNCAPTURABLE`).
    pub const fn from_table(byte: u8) -> Option<Level> {
        match Level::finite(byte) {
            Some(l) => Some(l),
            None if byte == Level::UNCAPTURABLE.0 => Some(Level::UNCAPTURABLE),
            None => None,
        }
    }

    /// The table byte.
    pub const fn get(self) -> u8 {
        self.0
    }

    /// Whether N is finite (`1..=MAX_LEVEL`).
    pub const fn is_finite(self) -> bool {
        self.0 >= 1 && self.0 <= Level::MAX.0
    }
}

// The sentinels sit above every finite level, PENDING apart from
// UNCAPTURABLE, and DEAD on UNCAPTURABLE's byte.
const _: () = assert!(Level::MAX.0 < Level::PENDING.0);
const _: () = assert!(Level::PENDING.0 < Level::UNCAPTURABLE.0);
const _: () = assert!(Level::DEAD.0 == Level::UNCAPTURABLE.0);

/// A level table entry a [`crate::Basin`] may hold: N in `1..=MAX_LEVEL` or
/// [`UNCAPTURABLE`].
pub(crate) fn is_valid_level(level: u8) -> bool {
    Level::from_table(level).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sentinels_are_the_table_bytes() {
        assert_eq!(UNCAPTURABLE, 255);
        assert_eq!(MAX_LEVEL, 250);
        assert_eq!(Level::PENDING.get(), 254);
        assert_eq!(Level::DEAD.get(), 255);
        assert_eq!(Level::DEAD, Level::UNCAPTURABLE);
        assert!(Level::MAX < Level::PENDING && Level::PENDING < Level::UNCAPTURABLE);
        assert!(!Level::PENDING.is_finite() && !Level::UNCAPTURABLE.is_finite());
    }

    #[test]
    fn finite_and_table_values() {
        assert_eq!(Level::finite(0), None);
        assert_eq!(Level::finite(1).map(Level::get), Some(1));
        assert_eq!(Level::finite(250).map(Level::get), Some(250));
        assert_eq!(Level::finite(251), None);
        assert_eq!(Level::finite(255), None);
        assert!(Level::finite(7).is_some_and(Level::is_finite));
        for byte in 0..=u8::MAX {
            let valid = (1..=250).contains(&byte) || byte == 255;
            assert_eq!(Level::from_table(byte).is_some(), valid, "{byte}");
            assert_eq!(is_valid_level(byte), valid, "{byte}");
            if let Some(l) = Level::from_table(byte) {
                assert_eq!(l.get(), byte);
            }
        }
        // the working value PENDING is no solved table's entry
        assert_eq!(Level::from_table(Level::PENDING.get()), None);
    }
}
