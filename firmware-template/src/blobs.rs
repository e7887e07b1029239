//! The weight blobs embedded in flash, and the hierarchy type the firmware ships.
//!
//! To put trained modules on the robot, replace `vectors/oa.blob`, `vectors/gs.blob` and
//! `vectors/scm.blob` (e.g. with `modrc train` output) and regenerate the test vector with
//! `cargo run --release -p modrc-core --example firmware_vectors -- --blobs DIR` (see README).
//! The blobs are validated at boot ([`load`]); their sizes and scheme must match [`Shipped`].

use modrc_core::blob::BlobError;
use modrc_core::recurrent::SeededQ15;
use modrc_core::{Esn, Hierarchy, ModuleKind};

/// Obstacle-avoidance module blob.
pub static OA_BLOB: &[u8] = include_bytes!("../vectors/oa.blob");
/// Goal-seeking module blob.
pub static GS_BLOB: &[u8] = include_bytes!("../vectors/gs.blob");
/// Switch-and-combination module blob.
pub static SCM_BLOB: &[u8] = include_bytes!("../vectors/scm.blob");

/// OA reservoir size (the paper: 300).
pub const OA_NEURONS: usize = 300;
/// GS reservoir size (the paper: 800).
pub const GS_NEURONS: usize = 800;
/// S&CM reservoir size (the paper: 1200).
pub const SCM_NEURONS: usize = 1200;

/// The shipped hierarchy: paper sizes, recurrent weights in the seeded Q15 form (nothing stored;
/// one LCG step per two weights, exact integer products).
pub type Shipped = Hierarchy<
    OA_NEURONS,
    GS_NEURONS,
    SCM_NEURONS,
    SeededQ15<OA_NEURONS>,
    SeededQ15<GS_NEURONS>,
    SeededQ15<SCM_NEURONS>,
>;

/// Which blob failed to load, and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadError {
    /// The module whose blob was rejected.
    pub module: ModuleKind,
    /// The decoder's reason.
    pub error: BlobError,
}

impl core::fmt::Display for LoadError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} blob rejected: {}", self.module, self.error)
    }
}

/// Decodes and validates the three embedded blobs into the shipped hierarchy (see [`load_from`]).
pub fn load() -> Result<Shipped, LoadError> {
    load_from(OA_BLOB, GS_BLOB, SCM_BLOB)
}

/// Decodes and validates three blobs into the shipped hierarchy.
///
/// The core builds modules by value, so the modules pass through this frame (≈100 KB of stack,
/// once, at boot) before they reach the caller's result; keep that result where it is (borrow it,
/// do not move it) so the ≈80 KB hierarchy is not copied again. Not inlined, so the decoding stack
/// is free again when the control loop runs.
#[inline(never)]
pub fn load_from(oa: &[u8], gs: &[u8], scm: &[u8]) -> Result<Shipped, LoadError> {
    let named = |module| move |error| LoadError { module, error };
    Ok(Hierarchy::new(
        Esn::from_blob(oa, ModuleKind::ObstacleAvoidance).map_err(named(ModuleKind::ObstacleAvoidance))?,
        Esn::from_blob(gs, ModuleKind::GoalSeeking).map_err(named(ModuleKind::GoalSeeking))?,
        Esn::from_blob(scm, ModuleKind::SwitchCombination).map_err(named(ModuleKind::SwitchCombination))?,
    ))
}
