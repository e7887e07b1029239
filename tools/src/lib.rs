//! # modrc-tools
//!
//! The library behind the `modrc` command line: learning the paper's modules by demonstration
//! (§III–V) on the host, and everything around it.
//!
//! | paper | module |
//! |---|---|
//! | §IV datasets: record a teacher in its arena (Fig. 4) | [`record`], [`dataset`] |
//! | ours: the learner drives, the teacher labels (DAgger, OA) | [`dagger`] |
//! | §II spectral radius 0.9, with a real eigensolver | [`spectral`] |
//! | eq. (3)–(5): drive, washout, ridge readout on `[u; x; y_prev; 1]` | [`train`] |
//! | Fig. 7: the S&CM's concatenated dataset, the degenerate fit | [`scm`] |
//! | run-time-sized ESN and the Fig. 6 hierarchy as controllers | [`dyn_esn`] |
//! | the core's reservoir loops for the CPU's widest vectors, same bits | [`dispatch`] |
//! | open-loop prediction, `.npz` export, blob inspection | [`predict`], [`export`], [`inspect`] |
//! | the command line | [`cli`] |
//!
//! ## Promises
//! * [`dyn_esn::DynEsn`] computes with the core's kernels only: on the same blob it gives the
//!   bits of `modrc_core::Esn`, so what is trained here runs unchanged on the robot. It runs
//!   them compiled for the widest vectors the CPU has ([`dispatch`]), with the same bits.
//! * Every random choice is seeded; the same options give the same blob, bit for bit.
//! * Every file is written atomically ([`atomic`]); every failure is a [`error::ToolError`]
//!   naming what was wrong (file, line and column of a dataset, module of a blob, flag).
pub mod atomic;
pub mod cli;
pub mod dagger;
pub mod dataset;
pub mod dispatch;
pub mod dyn_esn;
pub mod error;
pub mod experiments;
pub mod export;
pub mod inspect;
pub mod plot;
pub mod predict;
pub mod progress;
pub mod record;
pub mod report;
pub mod scm;
pub mod spectral;
pub mod synthetic;
pub mod train;

pub use dyn_esn::{DynEsn, DynHierarchy, DynModuleController};
pub use error::ToolError;
