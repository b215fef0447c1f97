//! The one error type of `omnicap-core`.

/// Everything that can go wrong in the model and solver.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum CoreError {
    /// A configuration field is out of its allowed range.
    #[error("invalid configuration: `{field}` {reason}")]
    InvalidConfig {
        /// Dotted path of the field, e.g. `robot.foot_radius_m`.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// No preset of that name is built in.
    #[error("unknown preset {name:?} (known: {known})")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The names that exist.
        known: String,
    },
    /// A level table does not match the grid it is used with.
    #[error("level table has {got} entries, the grid needs {expected}")]
    TableSize {
        /// Entries the grid needs, `(M+1)^4`.
        expected: usize,
        /// Entries supplied.
        got: usize,
    },
    /// A level table entry is neither a level in `1..=MAX_LEVEL` nor
    /// `UNCAPTURABLE`.
    #[error(
        "level table entry {index} holds the invalid level {level} (levels are 1..={}, {} = not capturable)",
        crate::level::MAX_LEVEL,
        crate::level::UNCAPTURABLE
    )]
    InvalidLevel {
        /// Index of the entry in state order.
        index: usize,
        /// The value found.
        level: u8,
    },
    /// A sole's level table (feet.md F3) holds level 0 exactly at the
    /// balanced grid states (the ICP inside the support sole): an entry
    /// breaks that.
    #[error(
        "level table entry {index} holds {level}, but the state {} balanced (level 0 is for exactly the grid states whose ICP lies inside the sole)",
        if *.balanced { "is" } else { "is not" }
    )]
    BalancedLevel {
        /// Index of the entry in state order.
        index: usize,
        /// The value found.
        level: u8,
        /// Whether the state is balanced.
        balanced: bool,
    },
    /// Stored per-level counts disagree with the level table.
    #[error(
        "per-level counts disagree with the level table at level {level}: stored {}, the table gives {}",
        count_text(*.stored),
        count_text(*.counted)
    )]
    LevelCounts {
        /// First level N (1-based) where they differ.
        level: usize,
        /// |P_N \ P_{N-1}| as stored (`None`: the stored list ends before N).
        stored: Option<u64>,
        /// Entries of the table equal to N (`None`: N is beyond the highest
        /// level in the table).
        counted: Option<u64>,
    },
    /// The basin recursion needs more levels than the u8 table can hold.
    #[error("the basin recursion did not converge within {0} levels")]
    LevelOverflow(u8),
    /// The caller cancelled the computation.
    #[error("computation cancelled")]
    Cancelled,
}

/// A per-level count for a message; `None` where the list has ended.
fn count_text(count: Option<u64>) -> String {
    match count {
        Some(n) => n.to_string(),
        None => "no count (the list ends before this level)".to_string(),
    }
}

impl CoreError {
    pub(crate) fn invalid(field: &'static str, reason: impl Into<String>) -> Self {
        CoreError::InvalidConfig {
            field,
            reason: reason.into(),
        }
    }
}

/// Result with [`CoreError`].
pub type Result<T, E = CoreError> = std::result::Result<T, E>;

/// The message of an error and of every cause under it, joined by ": ".
/// The omnicap crates' messages do not repeat their sources (a chain-aware
/// reporter such as `anyhow` would print them twice), so callers that show
/// a single string (the C API, the Python package) use this.
pub fn display_chain(e: &dyn std::error::Error) -> String {
    let mut msg = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        msg.push_str(": ");
        msg.push_str(&cause.to_string());
        source = cause.source();
    }
    msg
}

/// A float as messages show it: [`compact_f64`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompactF64(pub f64);

/// `v` for an error message: as `Display` writes it where that is short
/// (zero, and magnitudes in `[1e-4, 1e15)`: `0.25`, `-1`, `123456`), else
/// in exponent form (`1e300`, `-5e-324`, `1.5e-7`), never the hundreds of
/// digits `Display` gives 1e300 or 5e-324. Both forms parse back to `v`.
pub fn compact_f64(v: f64) -> CompactF64 {
    CompactF64(v)
}

impl std::fmt::Display for CompactF64 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("outer")]
    struct Outer(#[source] std::io::Error);

    #[test]
    fn display_chain_joins_every_cause_once() {
        let e = Outer(std::io::Error::other("inner"));
        assert_eq!(display_chain(&e), "outer: inner");
        assert_eq!(display_chain(&std::io::Error::other("alone")), "alone");
    }
}
