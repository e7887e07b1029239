//! The firmware's committed test vector, checked on the host side.
//!
//! `firmware-template/vectors/hierarchy.vec` holds the outputs the firmware must reproduce bit for
//! bit in QEMU. This test recomputes them with the host core from the committed blobs: if the core's
//! arithmetic changes, it fails here as well as on the microcontroller, and the vector must be
//! regenerated (`cargo run --release -p modrc-core --example firmware_vectors`, see its docs).

#[allow(dead_code)]
#[path = "../examples/firmware_vectors.rs"]
mod firmware_vectors;

use std::fs;
use std::path::Path;

use modrc_core::ModuleKind;

#[test]
fn committed_firmware_vector_matches_the_host_core() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware-template/vectors");
    let read = |name: &str| fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let blobs = [read("oa.blob"), read("gs.blob"), read("scm.blob")];
    let mut hierarchy = firmware_vectors::load(&blobs).expect("committed blobs load as the firmware's types");
    let computed = firmware_vectors::vector_file(&mut hierarchy);
    assert!(
        computed == read("hierarchy.vec"),
        "hierarchy.vec is stale: regenerate it with the firmware_vectors example"
    );
}

#[test]
fn demo_blobs_are_reproducible() {
    // The demo modules are a pure function of their seeds.
    for kind in [ModuleKind::ObstacleAvoidance, ModuleKind::GoalSeeking, ModuleKind::SwitchCombination] {
        assert_eq!(firmware_vectors::demo_blob(kind).unwrap(), firmware_vectors::demo_blob(kind).unwrap());
    }
}
