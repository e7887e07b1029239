//! The one error type of the tools: each variant says what was wrong and where.
//!
//! The CLI prints an error's `Display` and exits with [`ToolError::exit_code`] (never 0).

use std::path::PathBuf;

use modrc_core::blob::BlobError;
use modrc_core::definition::DefinitionError;
use modrc_core::recurrent::FormError;
use modrc_core::ModuleKind;

/// Everything that can go wrong in `modrc`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ToolError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A dataset file is malformed at a given place.
    #[error("{path}: line {line}, column {column}: {message}")]
    Dataset {
        /// The file.
        path: PathBuf,
        /// 1-based line in the file.
        line: u64,
        /// The column (name, or 1-based index when there is no name).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A dataset is well formed but cannot be used (too short, wrong content).
    #[error("dataset {what}: {message}")]
    DatasetContent {
        /// Which dataset.
        what: String,
        /// What is wrong.
        message: String,
    },
    /// A blob could not be parsed or validated.
    #[error("{path}: {source}")]
    Blob {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: BlobError,
    },
    /// A blob holds another module than the command needs.
    #[error("{path}: blob holds module {found}, but {expected} is needed here")]
    WrongModule {
        /// The file.
        path: PathBuf,
        /// The module needed.
        expected: ModuleKind,
        /// The module in the blob.
        found: ModuleKind,
    },
    /// A reservoir definition is invalid.
    #[error("{0}")]
    Definition(#[from] DefinitionError),
    /// A recurrent form cannot be built.
    #[error("{0}")]
    Form(#[from] FormError),
    /// Flags that cannot be used together or are out of range.
    #[error("invalid options: {0}")]
    Options(String),
    /// An arena name that is neither built in nor a readable file.
    #[error("unknown arena {name:?} (built-in arenas: {known}; seeded random rooms: room-<seed>; or a TOML file)")]
    UnknownArena {
        /// The name given.
        name: String,
        /// The built-in names.
        known: String,
    },
    /// The eigensolver failed.
    #[error("spectral radius: {0}")]
    Spectral(String),
    /// The ridge system could not be solved.
    #[error("ridge regression: {0}")]
    Solve(String),
    /// The simulator reported an error.
    #[error("simulation: {0}")]
    Simulation(String),
    /// Writing an `.npz` failed.
    #[error("{path}: writing npz: {message}")]
    Npz {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}

impl ToolError {
    /// The process exit code for this error: 2 for usage errors, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Options(_) | Self::UnknownArena { .. } => 2,
            _ => 1,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io { path: path.into(), source }
    }
}
