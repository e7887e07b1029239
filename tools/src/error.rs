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
    /// An arena (a TOML file, a seeded room, a built-in) could not be loaded.
    #[error("arena {name}: {message}")]
    Arena {
        /// The arena's name or file.
        name: String,
        /// What is wrong.
        message: String,
    },
    /// A plot could not be drawn or written.
    #[error("plot: {0}")]
    Plot(#[from] crate::plot::PlotError),
    /// A trained module failed while it ran (e.g. a first-layer module feeding the S&CM).
    #[error("running the {module} module: {message}")]
    ModuleRun {
        /// Which module.
        module: String,
        /// What failed.
        message: String,
    },
    /// Writing an `.npz` failed.
    #[error("{path}: writing npz: {message}")]
    Npz {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
}

impl From<modrc_sim::ConfigError> for ToolError {
    fn from(e: modrc_sim::ConfigError) -> Self {
        Self::Simulation(e.to_string())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usage_errors_exit_2_and_failures_at_run_time_1() {
        let usage = [ToolError::Options("x".into()), ToolError::UnknownArena { name: "a".into(), known: "b".into() }];
        assert!(usage.iter().all(|e| e.exit_code() == 2));
        let failures = [
            ToolError::ModuleRun { module: "gs".into(), message: "x".into() },
            ToolError::Arena { name: "a.toml".into(), message: "line 2".into() },
            ToolError::Plot(crate::plot::PlotError::Draw("x".into())),
            ToolError::Simulation("x".into()),
        ];
        assert!(failures.iter().all(|e| e.exit_code() == 1));
        assert_eq!(failures[0].to_string(), "running the gs module: x");
        assert_eq!(failures[1].to_string(), "arena a.toml: line 2");
        assert_eq!(failures[2].to_string(), "plot: drawing failed: x");
    }
}
