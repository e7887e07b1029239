//! modrc-tools: the library behind the `modrc` command line.
pub mod atomic;
pub mod dataset;
pub mod dyn_esn;
pub mod error;
pub mod export;
pub mod inspect;
pub mod predict;
pub mod progress;
pub mod scm;
pub mod spectral;
pub mod train;
