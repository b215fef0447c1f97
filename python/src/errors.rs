//! The Python exception classes and the mapping of the Rust library's
//! errors onto them.

use pyo3::create_exception;
use pyo3::exceptions::{
    PyException, PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError,
    PyValueError,
};
use pyo3::prelude::*;

create_exception!(
    omnicap,
    DatabaseError,
    PyException,
    "A database file could not be read (base class of the specific errors)."
);
create_exception!(
    omnicap,
    NotOmnicapFileError,
    DatabaseError,
    "The file is not an omnicap database (wrong magic bytes)."
);
create_exception!(
    omnicap,
    DatabaseTooOldError,
    DatabaseError,
    "The database was written in a format version this reader no longer reads."
);
create_exception!(
    omnicap,
    DatabaseTooNewError,
    DatabaseError,
    "The database was written by a newer omnicap."
);
create_exception!(
    omnicap,
    DatabaseTruncatedError,
    DatabaseError,
    "The file ends before its structure says it should."
);
create_exception!(
    omnicap,
    DatabaseChecksumError,
    DatabaseError,
    "A CRC-32 checksum does not match: the bytes were altered."
);
create_exception!(
    omnicap,
    DatabaseCorruptError,
    DatabaseError,
    "The structure is wrong although the checksums match (or the stored configuration is invalid)."
);
create_exception!(
    omnicap,
    DatabaseMismatchError,
    DatabaseError,
    "The parts of the database disagree (grid vs configuration, table size, per-level counts)."
);

pub(crate) fn register(py: Python<'_>, m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DatabaseError", py.get_type::<DatabaseError>())?;
    m.add("NotOmnicapFileError", py.get_type::<NotOmnicapFileError>())?;
    m.add("DatabaseTooOldError", py.get_type::<DatabaseTooOldError>())?;
    m.add("DatabaseTooNewError", py.get_type::<DatabaseTooNewError>())?;
    m.add(
        "DatabaseTruncatedError",
        py.get_type::<DatabaseTruncatedError>(),
    )?;
    m.add(
        "DatabaseChecksumError",
        py.get_type::<DatabaseChecksumError>(),
    )?;
    m.add(
        "DatabaseCorruptError",
        py.get_type::<DatabaseCorruptError>(),
    )?;
    m.add(
        "DatabaseMismatchError",
        py.get_type::<DatabaseMismatchError>(),
    )?;
    Ok(())
}

/// An `omnicap-io` error as a Python exception: file-system errors as the
/// matching `OSError` subclass, configuration errors as `ValueError`
/// (the message names the field), database errors as the
/// `DatabaseError` subclass of their kind.
pub(crate) fn io_error(e: omnicap_io::IoError) -> PyErr {
    use omnicap_io::IoError as E;
    let msg = e.to_string();
    match &e {
        E::File { source, .. } => match source.kind() {
            std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(msg),
            std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(msg),
            _ => PyOSError::new_err(msg),
        },
        E::ConfigSyntax { origin, .. } | E::ConfigInvalid { origin, .. }
            if origin == "<database>" =>
        {
            DatabaseCorruptError::new_err(msg)
        }
        E::ConfigSyntax { .. } | E::ConfigInvalid { .. } => PyValueError::new_err(msg),
        E::NotOurs { .. } => NotOmnicapFileError::new_err(msg),
        E::TooOld { .. } => DatabaseTooOldError::new_err(msg),
        E::TooNew { .. } => DatabaseTooNewError::new_err(msg),
        E::Truncated { .. } => DatabaseTruncatedError::new_err(msg),
        E::Checksum { .. } => DatabaseChecksumError::new_err(msg),
        E::Corrupt(_) => DatabaseCorruptError::new_err(msg),
        E::Mismatch(_) => DatabaseMismatchError::new_err(msg),
        E::NotRegular { kind, .. } if *kind == "a directory" => PyIsADirectoryError::new_err(msg),
        E::NotRegular { .. } => PyOSError::new_err(msg),
        // The magic matched but the file is longer than any valid database.
        E::TooLarge { .. } => DatabaseCorruptError::new_err(msg),
    }
}

/// An `omnicap-core` error (invalid configuration, unknown preset, ...) as
/// a `ValueError`; its message names the field.
pub(crate) fn core_error(e: omnicap_core::CoreError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An `omnicap-control` error (an option out of range) as a `ValueError`.
pub(crate) fn control_error(e: omnicap_control::ControlError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An `omnicap-sim` error (scenario field, TOML syntax) as a `ValueError`.
pub(crate) fn sim_error(e: omnicap_sim::SimError) -> PyErr {
    PyValueError::new_err(e.to_string())
}
