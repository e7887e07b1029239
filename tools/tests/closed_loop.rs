//! The learned modules drive the simulator in closed loop through `modrc_core::Controller`.

use modrc_core::ModuleKind;
use modrc_sim::{builtin, metrics, Simulation};
use modrc_tools::progress::Progress;
use modrc_tools::train::{train_module, ReservoirOverrides, TrainOptions};
use modrc_tools::{DynEsn, DynHierarchy, DynModuleController};

fn trained(kind: ModuleKind, arena: &str, seed: u64) -> DynEsn {
    let p = Progress::hidden();
    let data = modrc_tools::record::record(kind, arena, 6000, seed, &p).unwrap();
    let reservoir = ReservoirOverrides { neurons: Some(100), seed, ..Default::default() };
    train_module(kind, &data, &reservoir, &TrainOptions::default(), &p).unwrap().esn
}

#[test]
fn learned_modules_and_hierarchy_run_in_closed_loop() {
    let oa = trained(ModuleKind::ObstacleAvoidance, "oa-train", 1);
    let gs = trained(ModuleKind::GoalSeeking, "gs-train", 2);
    let mut controller = DynModuleController::new(oa.clone()).unwrap();
    let trace = Simulation::new(&builtin::arena("oa-test").unwrap(), 3).run(&mut controller, 2000).unwrap();
    let (collisions, travelled) = (metrics::collision_count(&trace), metrics::distance_travelled(&trace));
    println!("learned OA in oa-test: {collisions} collisions, {travelled:.2} m in 2000 steps");
    assert!(travelled > 1.0, "the learned OA keeps moving");
    let mut controller = DynModuleController::new(gs.clone()).unwrap();
    let trace = Simulation::new(&builtin::arena("gs-test").unwrap(), 3).run(&mut controller, 2000).unwrap();
    let caught = metrics::catches(&trace).len();
    println!("learned GS in gs-test: {caught} catches in 2000 steps");
    assert!(caught >= 1, "the learned GS reaches a target");
    assert!(DynModuleController::new(DynEsn::from_blob(&gs.to_blob()).unwrap()).is_ok());

    // The hierarchy runs (whatever it learned); same seed, same bits.
    let oa_data =
        modrc_tools::record::record(ModuleKind::ObstacleAvoidance, "oa-train", 2000, 1, &Progress::hidden()).unwrap();
    let gs_data =
        modrc_tools::record::record(ModuleKind::GoalSeeking, "gs-train", 2000, 2, &Progress::hidden()).unwrap();
    let reservoir = ReservoirOverrides { neurons: Some(60), seed: 4, ..Default::default() };
    let scm = modrc_tools::scm::train_scm(
        modrc_tools::scm::ScmData::Primitives { oa: &oa_data, gs: &gs_data },
        &reservoir,
        &TrainOptions::default(),
        &Default::default(),
        None,
        &Progress::hidden(),
    )
    .unwrap()
    .trained
    .esn;
    let run = || {
        let mut h = DynHierarchy::new(oa.clone(), gs.clone(), scm.clone()).unwrap();
        Simulation::new(&builtin::arena("hierarchy").unwrap(), 5).run(&mut h, 500).unwrap()
    };
    let (a, b) = (run(), run());
    assert_eq!(a.steps.len(), 500);
    let bits = |t: &modrc_sim::Trace| {
        t.steps.iter().map(|s| (s.speeds.left.to_bits(), s.speeds.right.to_bits())).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
}
