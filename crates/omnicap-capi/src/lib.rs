//! # omnicap-capi
//!
//! The C API of omnicap: `libomnicap.so` / `libomnicap.a` with the header
//! `include/omnicap.h` (generated from this file by cbindgen; see
//! `cbindgen.toml`). The Rust names below are the C names.
//!
//! ```c
//! omnicap_database *db; omnicap_controller *ctl; omnicap_decision d = OMNICAP_DECISION_INIT;
//! if (omnicap_database_load("nao-paper-m20-disk.ocdb", &db) != OMNICAP_OK) { puts(omnicap_last_error_message()); }
//! omnicap_controller_new(db, NULL, &ctl);   /* the controller keeps its own copy of the table */
//! omnicap_database_free(db);
//! omnicap_situation s = { {0, 0}, {-0.26, -0.14}, OMNICAP_SIDE_RIGHT, {0, 0}, {0, 0.10}, {0, 0.10} };
//! omnicap_controller_decide(ctl, &s, &d);    /* every control cycle: no allocation, any thread */
//! omnicap_controller_free(ctl);
//! ```
//!
//! Contract at the boundary:
//! - Every function returning [`omnicap_status`] returns [`omnicap_status::OMNICAP_OK`]
//!   or one value per error kind, and then [`omnicap_last_error_message`]
//!   says what went wrong (thread-local, UTF-8, naming the argument or field).
//! - No panic crosses the boundary: each call runs under `catch_unwind`; a
//!   caught panic (a bug) is reported as `OMNICAP_INTERNAL_ERROR`.
//! - NULL pointers give `OMNICAP_NULL_POINTER`. Enumerations coming from C
//!   are read as integers, so an out-of-range value is an error
//!   (`OMNICAP_INVALID_ARGUMENT`), never undefined behaviour.
//! - The decision struct is versioned by size: the caller sets
//!   `struct_size` (`OMNICAP_DECISION_INIT`), the library writes only that
//!   many bytes (fields are only ever appended) and refuses a size below
//!   `OMNICAP_DECISION_MIN_SIZE` without writing anything.
//! - [`omnicap_controller_decide`] first writes an `invalid` decision to
//!   `*out`; a NULL situation, an unknown side or a non-finite value leaves
//!   it there and returns an error status, so no error path yields a
//!   capturable answer. It allocates nothing (a test counts allocations),
//!   takes the controller by `const` pointer and may be called from several
//!   threads on one controller at once.
//!
//! The conversions between the Rust library's types and the C structs are
//! the few small (private) functions `situation_from_c`, `options_from_c`,
//! `decision_to_c` and `status_of_io_error` / `status_of_control_error`,
//! so a change of the Rust types is adapted in one place.

#![allow(unsafe_code)] // the C boundary; every block carries a SAFETY comment
#![allow(non_camel_case_types)] // the C names are the Rust names

use std::cell::{Cell, RefCell};
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use omnicap_control::{
    ControlError, Controller, ControllerOptions, Decision, Lookup, OutcomeKind, Side, Situation,
};
use omnicap_io::{Database, IoError};

/// Result of every fallible call: `OMNICAP_OK` (0) or the kind of error;
/// `omnicap_last_error_message()` then describes it.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum omnicap_status {
    /// Success.
    OMNICAP_OK = 0,
    /// A required pointer argument is NULL.
    OMNICAP_NULL_POINTER = 1,
    /// An argument is out of its range (an unknown enumeration value, a path
    /// that is not valid for this platform).
    OMNICAP_INVALID_ARGUMENT = 2,
    /// A situation holds a NaN or an infinity; the decision is `invalid`.
    OMNICAP_NON_FINITE_INPUT = 3,
    /// A controller option is out of range (`refine` outside 1..=16).
    OMNICAP_INVALID_OPTION = 4,
    /// Reading the file failed (missing, permissions, ...).
    OMNICAP_FILE_ERROR = 5,
    /// The configuration stored in the database does not parse.
    OMNICAP_CONFIG_SYNTAX = 6,
    /// The configuration stored in the database has a value out of range.
    OMNICAP_CONFIG_INVALID = 7,
    /// The file is not an omnicap database (wrong magic bytes).
    OMNICAP_NOT_A_DATABASE = 8,
    /// The database format is older than this library reads.
    OMNICAP_DATABASE_TOO_OLD = 9,
    /// The database was written by a newer omnicap.
    OMNICAP_DATABASE_TOO_NEW = 10,
    /// The file ends before its structure says it should.
    OMNICAP_DATABASE_TRUNCATED = 11,
    /// A checksum does not match: the bytes were altered.
    OMNICAP_DATABASE_CHECKSUM = 12,
    /// The structure is wrong although the checksums match.
    OMNICAP_DATABASE_CORRUPT = 13,
    /// The parts of the database disagree (level table vs grid).
    OMNICAP_DATABASE_MISMATCH = 14,
    /// A bug: a panic was caught at the boundary. Please report the message.
    OMNICAP_INTERNAL_ERROR = 15,
}

use omnicap_status::*;

/// Which foot supports the robot.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum omnicap_side {
    /// Right foot on the ground; the left foot swings (on the +y side).
    OMNICAP_SIDE_RIGHT = 0,
    /// Left foot on the ground; the right foot swings (on the -y side).
    OMNICAP_SIDE_LEFT = 1,
}

/// How the controller looks the state up (model.md section 7.3).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum omnicap_lookup {
    /// L(x, u) at the true state x (the default).
    OMNICAP_LOOKUP_EXACT = 0,
    /// The paper's eq. 28: the region of the nearest grid state.
    OMNICAP_LOOKUP_NEAREST_GRID = 1,
}

/// The kind of decision. Zero is `invalid`, so a zeroed decision never
/// reads as an answer.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum omnicap_outcome {
    /// Nothing was decided (NULL or non-finite input, unknown side).
    OMNICAP_OUTCOME_INVALID = 0,
    /// The ICP lies inside the support foot: no step needed (steps = 0).
    OMNICAP_OUTCOME_BALANCED = 1,
    /// A step to `landing` captures the robot in `steps` steps.
    OMNICAP_OUTCOME_STEP = 2,
    /// No candidate landing has a finite level; `landing` is a best effort
    /// (the candidate that brings the ICP nearest the new support foot).
    OMNICAP_OUTCOME_NOT_CAPTURABLE = 3,
}

/// What the controller is told each cycle, all in world xy.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct omnicap_situation {
    /// CoM position, m.
    pub com: [f64; 2],
    /// CoM velocity, m/s.
    pub com_vel: [f64; 2],
    /// Support foot side.
    pub support_side: omnicap_side,
    /// Support foot centre, m.
    pub support_pos: [f64; 2],
    /// Swing foot position, m.
    pub swing: [f64; 2],
    /// The footstep planner's reference landing position, m.
    pub reference: [f64; 2],
}

/// The controller's decision (model.md section 7).
///
/// Versioned by size: the caller sets `struct_size` to
/// `sizeof(omnicap_decision)` before each [`omnicap_controller_decide`]
/// (`omnicap_decision d = OMNICAP_DECISION_INIT;` does it). The library
/// writes only the first `min(struct_size, its own size)` bytes and sets
/// `struct_size` to the number it wrote, so a caller compiled against an
/// older or a newer header keeps working once fields are appended (they are
/// only ever appended, never reordered). A `struct_size` below
/// [`OMNICAP_DECISION_MIN_SIZE`] is refused and nothing is written.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct omnicap_decision {
    /// Size of this struct as the caller knows it, bytes: set by the caller
    /// (`sizeof(omnicap_decision)`); on return, the bytes the library wrote.
    pub struct_size: u32,
    /// What kind of decision this is.
    pub outcome: omnicap_outcome,
    /// True exactly for `balanced` and `step`.
    pub capturable: bool,
    /// Steps to capture N (0 when balanced); -1 when not capturable or invalid.
    pub steps: i32,
    /// Landing position of the swing foot in world xy, m; NaN when balanced
    /// or invalid.
    pub landing: [f64; 2],
    /// Step duration tau (eq. 7) from the swing foot's true position, s;
    /// NaN when balanced or invalid.
    pub step_duration_s: f64,
    /// The instantaneous capture point in world xy, xi = c + c_dot / omega0
    /// (eq. 2), m; NaN when invalid.
    pub icp: [f64; 2],
    /// The landing in the support frame, polar (r m, theta rad); NaN when
    /// `landing` is.
    pub landing_support_polar: [f64; 2],
    /// The state x in the support frame (eq. 5): r_cp m, theta_cp rad,
    /// r_sw m, theta_sw rad; NaN when invalid.
    pub state: [f64; 4],
    /// Level L(x, u) of the chosen landing (255 = not capturable).
    pub input_level: u32,
    /// The CoP choice held during the step (extended model E1): index into
    /// the model's CoP choices, 0 = the paper's (the point of the support
    /// foot nearest the ICP); -1 when balanced or invalid.
    pub cop_choice: i32,
    /// The CoP to hold during the step in world xy, m (fixed for the step);
    /// NaN when balanced or invalid.
    pub cop: [f64; 2],
    /// T_ds: time both feet stay down after the touchdown before the old
    /// support foot lifts, s (extended model E2; 0 in the paper's model);
    /// NaN when balanced or invalid.
    pub double_support_s: f64,
}

/// The smallest `omnicap_decision::struct_size` the library accepts, bytes:
/// the size of the first versioned decision struct (this one).
pub const OMNICAP_DECISION_MIN_SIZE: u32 = 136;
const _: () = assert!(size_of::<omnicap_decision>() == OMNICAP_DECISION_MIN_SIZE as usize);
const _: () = assert!(std::mem::offset_of!(omnicap_decision, struct_size) == 0);

/// Controller settings; pass NULL for the defaults (exact lookup, refine 1).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct omnicap_controller_options {
    /// State lookup mode.
    pub lookup: omnicap_lookup,
    /// Candidate landings: the input grid refined this many times per axis
    /// (1 = U_grid itself), 1..=16.
    pub refine: u32,
}

/// A loaded capture-basin database (`.ocdb`), opaque.
pub struct omnicap_database {
    db: Database,
}

/// A fall-avoidance controller, opaque. It owns its copy of the level
/// table, so the database may be freed once the controller exists.
pub struct omnicap_controller {
    ctl: Controller,
}

// ---------------------------------------------------------------------------
// Raw mirrors of the input structs: enumeration fields as plain integers, so
// that any bit pattern a C caller stores is a valid value to read.

#[repr(C)]
#[derive(Clone, Copy)]
struct RawSituation {
    com: [f64; 2],
    com_vel: [f64; 2],
    support_side: u32,
    support_pos: [f64; 2],
    swing: [f64; 2],
    reference: [f64; 2],
}

#[repr(C)]
#[derive(Clone, Copy)]
struct RawOptions {
    lookup: u32,
    refine: u32,
}

macro_rules! same_layout {
    ($a:ty, $b:ty, $($f:ident),*) => {
        const _: () = {
            assert!(size_of::<$a>() == size_of::<$b>());
            assert!(align_of::<$a>() == align_of::<$b>());
            $(assert!(std::mem::offset_of!($a, $f) == std::mem::offset_of!($b, $f));)*
        };
    };
}
same_layout!(
    RawSituation,
    omnicap_situation,
    com,
    com_vel,
    support_side,
    support_pos,
    swing,
    reference
);
same_layout!(RawOptions, omnicap_controller_options, lookup, refine);
const _: () = assert!(size_of::<omnicap_side>() == size_of::<u32>());
const _: () = assert!(size_of::<omnicap_lookup>() == size_of::<u32>());

// ---------------------------------------------------------------------------
// The conversions (the one place to adapt when the Rust types change).

/// A C situation as the controller's [`Situation`]; the error is the static
/// message naming the bad field.
fn situation_from_c(s: &RawSituation) -> Result<Situation, (omnicap_status, &'static CStr)> {
    let support_side = match s.support_side {
        0 => Side::Right,
        1 => Side::Left,
        _ => {
            return Err((
                OMNICAP_INVALID_ARGUMENT,
                c"omnicap_controller_decide: situation->support_side is neither OMNICAP_SIDE_RIGHT nor OMNICAP_SIDE_LEFT",
            ));
        }
    };
    let fields: [(&[f64; 2], &'static CStr); 5] = [
        (
            &s.com,
            c"omnicap_controller_decide: situation->com is not finite",
        ),
        (
            &s.com_vel,
            c"omnicap_controller_decide: situation->com_vel is not finite",
        ),
        (
            &s.support_pos,
            c"omnicap_controller_decide: situation->support_pos is not finite",
        ),
        (
            &s.swing,
            c"omnicap_controller_decide: situation->swing is not finite",
        ),
        (
            &s.reference,
            c"omnicap_controller_decide: situation->reference is not finite",
        ),
    ];
    for (v, message) in fields {
        if !v.iter().all(|x| x.is_finite()) {
            return Err((OMNICAP_NON_FINITE_INPUT, message));
        }
    }
    Ok(Situation {
        com_world: s.com.into(),
        com_vel_world: s.com_vel.into(),
        support_side,
        support_world: s.support_pos.into(),
        swing_world: s.swing.into(),
        reference_world: s.reference.into(),
    })
}

/// C controller options as [`ControllerOptions`] (range of `refine` is
/// checked by [`Controller::new`]).
fn options_from_c(o: &RawOptions) -> Result<ControllerOptions, (omnicap_status, &'static CStr)> {
    let lookup = match o.lookup {
        0 => Lookup::Exact,
        1 => Lookup::NearestGrid,
        _ => {
            return Err((
                OMNICAP_INVALID_ARGUMENT,
                c"omnicap_controller_new: options->lookup is neither OMNICAP_LOOKUP_EXACT nor OMNICAP_LOOKUP_NEAREST_GRID",
            ));
        }
    };
    Ok(ControllerOptions {
        lookup,
        refine: o.refine,
    })
}

const NAN2: [f64; 2] = [f64::NAN; 2];

/// The decision written for every error of `omnicap_controller_decide`.
const INVALID_DECISION: omnicap_decision = omnicap_decision {
    struct_size: OMNICAP_DECISION_MIN_SIZE,
    outcome: omnicap_outcome::OMNICAP_OUTCOME_INVALID,
    capturable: false,
    steps: -1,
    landing: NAN2,
    step_duration_s: f64::NAN,
    icp: NAN2,
    landing_support_polar: NAN2,
    state: [f64::NAN; 4],
    input_level: omnicap_core::UNCAPTURABLE as u32,
    cop_choice: -1,
    cop: NAN2,
    double_support_s: f64::NAN,
};

/// The controller's [`Decision`] as the C struct.
fn decision_to_c(d: &Decision) -> omnicap_decision {
    let outcome = match d.outcome.kind() {
        OutcomeKind::Balanced => omnicap_outcome::OMNICAP_OUTCOME_BALANCED,
        OutcomeKind::Step => omnicap_outcome::OMNICAP_OUTCOME_STEP,
        OutcomeKind::NotCapturable => omnicap_outcome::OMNICAP_OUTCOME_NOT_CAPTURABLE,
        OutcomeKind::InvalidInput => return INVALID_DECISION,
    };
    let capturable = d.is_capturable();
    let landing = d.landing();
    omnicap_decision {
        struct_size: OMNICAP_DECISION_MIN_SIZE,
        outcome,
        capturable,
        steps: match d.steps() {
            Some(n) if capturable => i32::from(n),
            _ => -1,
        },
        landing: d.landing_world().unwrap_or(NAN2),
        step_duration_s: d.step_duration_s().unwrap_or(f64::NAN),
        icp: d.icp_world.unwrap_or(NAN2),
        landing_support_polar: d.landing_support().map_or(NAN2, |u| [u.r, u.theta]),
        state: [
            d.state.icp.r,
            d.state.icp.theta,
            d.state.swing.r,
            d.state.swing.theta,
        ],
        input_level: u32::from(d.input_level()),
        cop_choice: landing
            .and_then(|l| i32::try_from(l.cop_choice).ok())
            .unwrap_or(-1),
        cop: d.cop_world().unwrap_or(NAN2),
        double_support_s: d.double_support_s().unwrap_or(f64::NAN),
    }
}

/// The number of bytes of the decision to write for a caller whose struct
/// has `struct_size` bytes: `min(struct_size, ours)`, or `None` when it is
/// below [`OMNICAP_DECISION_MIN_SIZE`] (an unset or pre-versioning struct).
fn decision_bytes(struct_size: u32) -> Option<usize> {
    (struct_size >= OMNICAP_DECISION_MIN_SIZE)
        .then(|| (struct_size as usize).min(size_of::<omnicap_decision>()))
}

/// Writes the first `bytes` bytes of `d` (with `struct_size = bytes`) to `out`.
///
/// # Safety
/// `out` is writable for `bytes` bytes, `bytes <= size_of::<omnicap_decision>()`.
unsafe fn write_decision(out: *mut omnicap_decision, d: &omnicap_decision, bytes: usize) {
    let mut d = *d;
    d.struct_size = bytes as u32; // bytes <= 136
    // SAFETY: `out` is writable for `bytes` bytes (the caller's struct_size)
    // and the source is a whole decision; copying as MaybeUninit<u8> keeps
    // the padding bytes' uninitialised state, which is sound. Fields are
    // only appended, so the prefix is the caller's struct.
    unsafe {
        std::ptr::copy_nonoverlapping(
            (&raw const d).cast::<std::mem::MaybeUninit<u8>>(),
            out.cast::<std::mem::MaybeUninit<u8>>(),
            bytes,
        );
    }
}

/// The status of a database error (one per kind).
fn status_of_io_error(e: &IoError) -> omnicap_status {
    match e {
        IoError::File { .. } => OMNICAP_FILE_ERROR,
        IoError::ConfigSyntax { .. } => OMNICAP_CONFIG_SYNTAX,
        IoError::ConfigInvalid { .. } => OMNICAP_CONFIG_INVALID,
        IoError::NotOurs { .. } => OMNICAP_NOT_A_DATABASE,
        IoError::TooOld { .. } => OMNICAP_DATABASE_TOO_OLD,
        IoError::TooNew { .. } => OMNICAP_DATABASE_TOO_NEW,
        IoError::Truncated { .. } => OMNICAP_DATABASE_TRUNCATED,
        IoError::Checksum { .. } => OMNICAP_DATABASE_CHECKSUM,
        IoError::Corrupt(_) => OMNICAP_DATABASE_CORRUPT,
        IoError::Mismatch(_) => OMNICAP_DATABASE_MISMATCH,
        IoError::NotRegular { .. } => OMNICAP_FILE_ERROR,
        // The magic matched but the file is longer than any valid database.
        IoError::TooLarge { .. } => OMNICAP_DATABASE_CORRUPT,
    }
}

/// The status of a controller construction error.
fn status_of_control_error(e: &ControlError) -> omnicap_status {
    match e {
        ControlError::Core(_) => OMNICAP_DATABASE_MISMATCH,
        ControlError::InvalidOption { .. } => OMNICAP_INVALID_OPTION,
    }
}

// ---------------------------------------------------------------------------
// The thread-local last error.

thread_local! {
    /// The message of the last failing call on this thread. A plain pointer
    /// with constant initialisation: setting it to a static message (what
    /// `decide` does) neither allocates nor registers a destructor.
    static LAST_ERROR: Cell<*const c_char> = const { Cell::new(c"".as_ptr()) };
    /// Storage for formatted messages (calls other than `decide`).
    static LAST_OWNED: RefCell<Option<CString>> = const { RefCell::new(None) };
}

fn set_static_error(message: &'static CStr) {
    LAST_ERROR.set(message.as_ptr());
}

fn set_error(message: String) {
    let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
    let ptr = message.as_ptr(); // the heap buffer does not move with the CString
    let stored = LAST_OWNED.try_with(|o| {
        if let Ok(mut slot) = o.try_borrow_mut() {
            *slot = Some(message);
            LAST_ERROR.set(ptr);
            true
        } else {
            false
        }
    });
    if stored != Ok(true) {
        set_static_error(c"(error message unavailable)");
    }
}

/// Runs `f` with panics caught; a panic becomes `OMNICAP_INTERNAL_ERROR`.
fn guarded(function: &str, f: impl FnOnce() -> omnicap_status) -> omnicap_status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(status) => status,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .copied()
                .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
                .unwrap_or("unknown panic");
            set_error(format!(
                "{function}: internal error (please report it): {what}"
            ));
            OMNICAP_INTERNAL_ERROR
        }
    }
}

#[cfg(unix)]
fn path_from_c(path: &CStr) -> Option<PathBuf> {
    use std::os::unix::ffi::OsStrExt;
    Some(PathBuf::from(std::ffi::OsStr::from_bytes(path.to_bytes())))
}

#[cfg(not(unix))]
fn path_from_c(path: &CStr) -> Option<PathBuf> {
    path.to_str().ok().map(PathBuf::from)
}

// ---------------------------------------------------------------------------
// The exported functions.

/// The message of the last failing call on this thread (UTF-8, never NULL;
/// empty before any failure). Valid until the next failing call on the
/// same thread; successful calls leave it unchanged.
#[unsafe(no_mangle)]
pub extern "C" fn omnicap_last_error_message() -> *const c_char {
    LAST_ERROR.try_with(Cell::get).unwrap_or(c"".as_ptr())
}

/// The library version, e.g. "0.1.0" (static, never NULL).
#[unsafe(no_mangle)]
pub extern "C" fn omnicap_version() -> *const c_char {
    const VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => c"unknown",
        };
    VERSION.as_ptr()
}

/// Loads and checks a database file (`omnicap compute` writes one). On
/// success `*out` owns it (free with `omnicap_database_free`); on failure
/// `*out` is NULL and the status names the kind of error.
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `out` is NULL or points to
/// writable storage for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn omnicap_database_load(
    path: *const c_char,
    out: *mut *mut omnicap_database,
) -> omnicap_status {
    guarded("omnicap_database_load", || {
        if out.is_null() {
            set_static_error(c"omnicap_database_load: out is NULL");
            return OMNICAP_NULL_POINTER;
        }
        // SAFETY: `out` is non-NULL and, by the contract, writable.
        unsafe { out.write(std::ptr::null_mut()) };
        if path.is_null() {
            set_static_error(c"omnicap_database_load: path is NULL");
            return OMNICAP_NULL_POINTER;
        }
        // SAFETY: `path` is non-NULL and, by the contract, NUL-terminated.
        let path = unsafe { CStr::from_ptr(path) };
        let Some(path) = path_from_c(path) else {
            set_error(format!(
                "omnicap_database_load: path {path:?} is not valid UTF-8"
            ));
            return OMNICAP_INVALID_ARGUMENT;
        };
        match Database::load(&path) {
            Ok(db) => {
                let db = Box::into_raw(Box::new(omnicap_database { db }));
                // SAFETY: as above.
                unsafe { out.write(db) };
                OMNICAP_OK
            }
            Err(e) => {
                // a file error names the path itself
                set_error(match e {
                    IoError::File { .. } | IoError::NotRegular { .. } => {
                        format!(
                            "omnicap_database_load: {}",
                            omnicap_core::error::display_chain(&e)
                        )
                    }
                    _ => format!(
                        "omnicap_database_load: {}: {}",
                        path.display(),
                        omnicap_core::error::display_chain(&e)
                    ),
                });
                status_of_io_error(&e)
            }
        }
    })
}

/// Frees a database (NULL is a no-op).
///
/// # Safety
/// `db` is NULL or a pointer from `omnicap_database_load` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn omnicap_database_free(db: *mut omnicap_database) {
    // The status is dropped: a panic in a destructor is reported in the
    // last error message only.
    let _ = guarded("omnicap_database_free", || {
        if !db.is_null() {
            // SAFETY: by the contract `db` came from Box::into_raw in
            // omnicap_database_load and is freed once.
            drop(unsafe { Box::from_raw(db) });
        }
        OMNICAP_OK
    });
}

/// Builds a controller for a database (`options` NULL: exact lookup,
/// refine 1). The controller copies the level table, so `db` may be freed
/// afterwards. On failure `*out` is NULL.
///
/// # Safety
/// `db` is NULL or a live database; `options` is NULL or points to a
/// readable `omnicap_controller_options`; `out` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn omnicap_controller_new(
    db: *const omnicap_database,
    options: *const omnicap_controller_options,
    out: *mut *mut omnicap_controller,
) -> omnicap_status {
    guarded("omnicap_controller_new", || {
        if out.is_null() {
            set_static_error(c"omnicap_controller_new: out is NULL");
            return OMNICAP_NULL_POINTER;
        }
        // SAFETY: `out` is non-NULL and, by the contract, writable.
        unsafe { out.write(std::ptr::null_mut()) };
        if db.is_null() {
            set_static_error(c"omnicap_controller_new: database is NULL");
            return OMNICAP_NULL_POINTER;
        }
        // SAFETY: `db` is non-NULL and, by the contract, a live database.
        let db = unsafe { &(*db).db };
        let options = if options.is_null() {
            ControllerOptions::default()
        } else {
            // SAFETY: `options` is non-NULL and readable; RawOptions has the
            // layout of omnicap_controller_options (checked at compile time)
            // with every field valid for any bits.
            let raw = unsafe { options.cast::<RawOptions>().read_unaligned() };
            match options_from_c(&raw) {
                Ok(o) => o,
                Err((status, message)) => {
                    set_static_error(message);
                    return status;
                }
            }
        };
        let problem = match db.problem() {
            Ok(p) => p,
            Err(e) => {
                set_error(format!(
                    "omnicap_controller_new: {}",
                    omnicap_core::error::display_chain(&e)
                ));
                return status_of_io_error(&e);
            }
        };
        match Controller::new(problem, db.levels().to_vec(), options) {
            Ok(ctl) => {
                let ctl = Box::into_raw(Box::new(omnicap_controller { ctl }));
                // SAFETY: as above.
                unsafe { out.write(ctl) };
                OMNICAP_OK
            }
            Err(e) => {
                set_error(format!(
                    "omnicap_controller_new: {}",
                    omnicap_core::error::display_chain(&e)
                ));
                status_of_control_error(&e)
            }
        }
    })
}

/// Frees a controller (NULL is a no-op). No `decide` call on it may be in
/// progress.
///
/// # Safety
/// `ctl` is NULL or a pointer from `omnicap_controller_new` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn omnicap_controller_free(ctl: *mut omnicap_controller) {
    let _ = guarded("omnicap_controller_free", || {
        if !ctl.is_null() {
            // SAFETY: by the contract `ctl` came from Box::into_raw in
            // omnicap_controller_new and is freed once.
            drop(unsafe { Box::from_raw(ctl) });
        }
        OMNICAP_OK
    });
}

/// Decides the next step (model.md section 7): how many steps the robot
/// needs, where the swing foot lands, how long the step takes, where the CoP
/// is held during it and how long the double support lasts.
///
/// Real-time safe: allocates nothing, takes no lock, and may be called from
/// several threads on one controller at once. The caller sets
/// `out->struct_size` (`omnicap_decision d = OMNICAP_DECISION_INIT;`): below
/// `OMNICAP_DECISION_MIN_SIZE` it is `OMNICAP_INVALID_ARGUMENT` and nothing
/// is written. Otherwise `*out` (its first `struct_size` bytes) is first set
/// to an `invalid` decision; a NULL controller or situation
/// (`OMNICAP_NULL_POINTER`), an unknown `support_side`
/// (`OMNICAP_INVALID_ARGUMENT`) or a NaN or infinity
/// (`OMNICAP_NON_FINITE_INPUT`) leave it so. With a NULL `out` nothing is
/// written.
///
/// # Safety
/// `ctl` is NULL or a live controller; `situation` is NULL or points to a
/// readable `omnicap_situation`; `out` is NULL or points to a readable
/// `struct_size` followed by writable storage of `struct_size` bytes in all.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn omnicap_controller_decide(
    ctl: *const omnicap_controller,
    situation: *const omnicap_situation,
    out: *mut omnicap_decision,
) -> omnicap_status {
    // The bytes of *out the caller's struct has (None: refused, write nothing).
    let out_bytes = || -> Option<usize> {
        // SAFETY: `out` is non-NULL (checked by the caller of this closure)
        // and, by the contract, its struct_size (offset 0) is readable.
        decision_bytes(unsafe { out.cast::<u32>().read_unaligned() })
    };
    // No allocation on any path but a caught panic: errors set static messages.
    match catch_unwind(AssertUnwindSafe(|| {
        if out.is_null() {
            set_static_error(c"omnicap_controller_decide: out is NULL");
            return OMNICAP_NULL_POINTER;
        }
        let Some(bytes) = out_bytes() else {
            set_static_error(
                c"omnicap_controller_decide: out->struct_size is below OMNICAP_DECISION_MIN_SIZE (set it to sizeof(omnicap_decision), e.g. with OMNICAP_DECISION_INIT)",
            );
            return OMNICAP_INVALID_ARGUMENT;
        };
        // SAFETY: `out` is writable for `bytes` bytes by the contract.
        unsafe { write_decision(out, &INVALID_DECISION, bytes) };
        if ctl.is_null() {
            set_static_error(c"omnicap_controller_decide: controller is NULL");
            return OMNICAP_NULL_POINTER;
        }
        if situation.is_null() {
            set_static_error(c"omnicap_controller_decide: situation is NULL");
            return OMNICAP_NULL_POINTER;
        }
        // SAFETY: `situation` is non-NULL and readable; RawSituation has the
        // layout of omnicap_situation (checked at compile time) with every
        // field valid for any bits, so an out-of-range side is not UB.
        let raw = unsafe { situation.cast::<RawSituation>().read_unaligned() };
        let s = match situation_from_c(&raw) {
            Ok(s) => s,
            Err((status, message)) => {
                set_static_error(message);
                return status;
            }
        };
        // SAFETY: `ctl` is non-NULL and, by the contract, live; Controller
        // is Sync and decide takes &self, so shared use across threads is sound.
        let ctl = unsafe { &(*ctl).ctl };
        let d = ctl.decide(&s);
        let status = if d.outcome.kind() == OutcomeKind::InvalidInput {
            set_static_error(
                c"omnicap_controller_decide: the controller rejected the situation as invalid",
            );
            OMNICAP_NON_FINITE_INPUT
        } else {
            OMNICAP_OK
        };
        // SAFETY: as above.
        unsafe { write_decision(out, &decision_to_c(&d), bytes) };
        status
    })) {
        Ok(status) => status,
        Err(_) => {
            set_static_error(
                c"omnicap_controller_decide: internal error (a panic was caught; please report it)",
            );
            if !out.is_null()
                && let Some(bytes) = out_bytes()
            {
                // SAFETY: as above.
                unsafe { write_decision(out, &INVALID_DECISION, bytes) };
            }
            OMNICAP_INTERNAL_ERROR
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_io_error_kind_has_its_own_status() {
        let errors = [
            IoError::File {
                action: "reading",
                path: "x".into(),
                source: std::io::Error::other("x"),
            },
            IoError::ConfigSyntax {
                origin: "x".into(),
                message: "x".into(),
            },
            IoError::ConfigInvalid {
                origin: "x".into(),
                source: omnicap_core::CoreError::InvalidConfig {
                    field: "x",
                    reason: "x".into(),
                },
            },
            IoError::NotOurs { found: vec![] },
            IoError::TooOld {
                found: 0,
                min: 1,
                max: 1,
            },
            IoError::TooNew { found: 2, max: 1 },
            IoError::Truncated {
                what: "x".into(),
                offset: 0,
                needed: 1,
                len: 0,
            },
            IoError::Checksum {
                section: "x".into(),
                found: 0,
                expected: 1,
            },
            IoError::Corrupt("x".into()),
            IoError::Mismatch("x".into()),
        ];
        let mut statuses: Vec<u32> = errors
            .iter()
            .map(|e| status_of_io_error(e) as u32)
            .collect();
        assert!(statuses.iter().all(|&s| s != OMNICAP_OK as u32));
        statuses.sort_unstable();
        statuses.dedup();
        assert_eq!(statuses.len(), errors.len());
        // Not a regular file is a file error; too large for a database whose
        // magic matched is a corrupt one.
        let not_regular = IoError::NotRegular {
            path: "x".into(),
            kind: "a FIFO",
        };
        assert_eq!(
            status_of_io_error(&not_regular) as u32,
            OMNICAP_FILE_ERROR as u32
        );
        let too_large = IoError::TooLarge {
            what: "x".into(),
            len: 2,
            max: 1,
        };
        assert_eq!(
            status_of_io_error(&too_large) as u32,
            OMNICAP_DATABASE_CORRUPT as u32
        );
    }

    #[test]
    fn formatted_and_static_messages_alternate() {
        set_error("first\0message".into());
        // SAFETY: the pointer is valid until the next failing call here.
        let m = unsafe { CStr::from_ptr(omnicap_last_error_message()) };
        assert_eq!(m.to_str().unwrap_or("?"), "first\\0message");
        set_static_error(c"second");
        // SAFETY: as above.
        let m = unsafe { CStr::from_ptr(omnicap_last_error_message()) };
        assert_eq!(m.to_bytes(), b"second");
    }

    #[test]
    fn decision_bytes_is_the_known_prefix() {
        assert_eq!(decision_bytes(0), None);
        assert_eq!(decision_bytes(OMNICAP_DECISION_MIN_SIZE - 8), None);
        assert_eq!(decision_bytes(OMNICAP_DECISION_MIN_SIZE), Some(136));
        assert_eq!(decision_bytes(1000), Some(136));
    }

    #[test]
    fn version_is_the_package_version() {
        // SAFETY: a static NUL-terminated string.
        let v = unsafe { CStr::from_ptr(omnicap_version()) };
        assert_eq!(v.to_str().ok(), Some(env!("CARGO_PKG_VERSION")));
    }
}
