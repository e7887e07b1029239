//! Learned modules reach a stated NRMSE bound on held-out demonstrations, training gives the same
//! bits on any number of threads and on every platform, `predict` reproduces the training fit, and
//! the S&CM's degenerate fit is detected.

use modrc_core::normalise::InputMap;
use modrc_core::teacher::RedSwitchParams;
use modrc_core::ModuleKind;
use modrc_sim::SimConfig;
use modrc_tools::experiments::pipeline::{
    record_demonstrations, train_exploring_oa, train_first_layer, train_scm_variant, ExploringOa, OaInputs, ScmVariant,
    Sizes, SMALL_OA_INPUT_MAGNITUDE,
};
use modrc_tools::predict::{predict, Feedback};
use modrc_tools::progress::Progress;
use modrc_tools::record::{record_with, ActionNoise, OaTeacher, RecordOptions};
use modrc_tools::scm::{train_scm, Fill, ScmData, ScmOptions};
use modrc_tools::synthetic;
use modrc_tools::train::{split_point, train_module, ReservoirOverrides, Scheme, TrainOptions};

fn small(neurons: u32, scheme: Scheme) -> ReservoirOverrides {
    ReservoirOverrides { neurons: Some(neurons), scheme, seed: 7, ..Default::default() }
}

/// Held-out bounds at 100 neurons and 3000 samples (measured values are printed).
const OA_BOUND: f64 = 0.2;
const GS_BOUND: f64 = 0.45;

#[test]
fn oa_and_gs_learn_below_the_bound_in_both_schemes() {
    for scheme in [Scheme::NormalF32, Scheme::UniformQ15] {
        let cases = [
            (ModuleKind::ObstacleAvoidance, synthetic::obstacle_avoidance(3000, 1), OA_BOUND),
            (ModuleKind::GoalSeeking, synthetic::goal_seeking(3000, 2), GS_BOUND),
        ];
        for (kind, data, bound) in cases {
            let options = TrainOptions::default();
            let t = train_module(kind, &data, &small(100, scheme), &options, &Progress::hidden()).unwrap();
            let r = &t.report;
            println!(
                "{kind} {scheme:?}: train {:.4} val {:.4} free {:.4} ridge {:e}",
                r.nrmse_train, r.nrmse_validation, r.nrmse_free_run, r.ridge
            );
            assert!(r.nrmse_validation < bound && r.nrmse_free_run < bound, "{kind}: {r:?}");
            assert!((r.scale - 0.9 / r.raw_spectral_radius as f32).abs() < 1e-6);
        }
    }
}

#[test]
fn training_gives_the_same_bits_on_any_number_of_threads() {
    // Enough rows and neurons for a thread-dependent split to show: the rayon fold/reduce that
    // `accumulate` replaced gave other bits on 1 and 2 threads here.
    let options = RecordOptions {
        oa_teacher: OaTeacher::WallFollower,
        action_noise: ActionNoise::RECOVERY,
        ..RecordOptions::default()
    };
    let data =
        record_with(ModuleKind::ObstacleAvoidance, "oa-train", 60_000, 0, &options, &Progress::hidden()).unwrap();
    let reservoir = ReservoirOverrides { bias: Some(1.0), bias_fraction: Some(0.5), ..small(300, Scheme::NormalF32) };
    let train = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let t = train_module(
                ModuleKind::ObstacleAvoidance,
                &data,
                &reservoir,
                &TrainOptions::default(),
                &Progress::hidden(),
            );
            t.unwrap().esn.to_blob()
        })
    };
    let one = train(1);
    for threads in [2, 3, 5] {
        assert!(train(threads) == one, "{threads} threads train other bits than one");
    }
}

/// FNV-1a 64 of a blob's bytes.
fn blob_digest(blob: &[u8]) -> u64 {
    blob.iter().fold(0xCBF2_9CE4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3))
}

/// Every transcendental function between a seed and a blob is the `libm` crate's (recording's
/// simulator and action noise, the spectral radius, the ridge grid, the `y_prev` noise, DAgger's
/// closed loop), so a pipeline seed trains the same blobs on every platform. These digests pin the
/// quick pipeline's four modules for seed 1; CI checks them on glibc and on musl.
///
/// They fail on any change of a blob's bits, but they are not the sensitive check for the
/// simulator: its readings are f32 and its camera blocks 0 or 1, so an ulp of the robot's pose
/// rarely reaches a dataset (the std kinematics, camera or sensor noise swapped back in on glibc
/// left these digests as they are). The closer checks are the pinned trajectories of
/// `host-sim/tests/invariants.rs`, whose f64 poses show an ulp wherever one arises (the std
/// kinematics fail them), and `.ci/same-output-on-musl`, which compares every output of a run.
#[test]
fn training_gives_the_same_bits_on_every_platform() {
    let (sizes, seed, p) = (Sizes::QUICK, 1, Progress::hidden());
    let demos = record_demonstrations(&sizes, &SimConfig::default(), RedSwitchParams::DEFAULT, seed, &p).unwrap();
    let (paper_oa, gs) = train_first_layer(&demos, &sizes, Scheme::NormalF32, seed, &p).unwrap();
    let exploring = |recipe| {
        train_exploring_oa(recipe, &demos.exploring.oa, &sizes, &SimConfig::default(), Scheme::NormalF32, seed, &p)
            .unwrap()
    };
    let exploring_oa = exploring(ExploringOa::SHIPPED);
    // The input map's logistic (libm's expf) must give the same bits on every platform too.
    let gated_oa = exploring(ExploringOa::with_inputs(OaInputs { map: InputMap::WALL_FOLLOWER_GATE, magnitude: None }));
    let small_oa = exploring(ExploringOa::with_inputs(OaInputs {
        map: InputMap::WALL_FOLLOWER_GATE,
        magnitude: Some(SMALL_OA_INPUT_MAGNITUDE),
    }));
    let scm =
        train_scm_variant(&demos, &paper_oa.esn, &gs.esn, &ScmVariant::paper(sizes.scm_neurons), seed, &p).unwrap();
    let got = [
        ("paper OA", blob_digest(&paper_oa.esn.to_blob())),
        ("GS", blob_digest(&gs.esn.to_blob())),
        ("exploring OA", blob_digest(&exploring_oa.esn.to_blob())),
        ("exploring OA, follow-gate map", blob_digest(&gated_oa.esn.to_blob())),
        ("exploring OA, follow-gate map, small input weights", blob_digest(&small_oa.esn.to_blob())),
        ("paper S&CM", blob_digest(&scm.esn.to_blob())),
    ];
    let pinned = [
        ("paper OA", 0x59B4_A520_F7CB_1C06),
        ("GS", 0x3470_2E54_B4BD_E82D),
        ("exploring OA", 0x91DD_5A60_CC11_58CD),
        ("exploring OA, follow-gate map", 0x45E7_F04B_B57B_4118),
        ("exploring OA, follow-gate map, small input weights", 0x332B_1FEF_45D1_78DB),
        ("paper S&CM", 0x2497_18D6_9437_9753),
    ];
    assert_eq!(got, pinned, "a pipeline seed trained other bits: {got:x?}");
}

#[test]
fn predict_on_the_training_data_reproduces_the_training_fit() {
    let data = synthetic::obstacle_avoidance(2000, 3);
    let options = TrainOptions { washout: 50, ..Default::default() };
    let t = train_module(
        ModuleKind::ObstacleAvoidance,
        &data,
        &small(60, Scheme::NormalF32),
        &options,
        &Progress::hidden(),
    )
    .unwrap();
    let esn = modrc_tools::dyn_esn::DynEsn::from_blob(&t.esn.to_blob()).unwrap();
    let p = predict(&esn, None, &data, Feedback::TeacherForced).unwrap();
    let split = split_point(data.len(), options.validation_fraction);
    assert_eq!(p.nrmse(50..split, 50..data.len()), t.report.nrmse_train);
    assert_eq!(p.nrmse(split..data.len(), 50..data.len()), t.report.nrmse_validation);
    assert_eq!(esn.training().nrmse_train, t.report.nrmse_train as f32);
    // Free run from rest over the whole dataset is worse than teacher forcing, but still bounded.
    let free = predict(&esn, None, &data, Feedback::FreeRun).unwrap();
    assert!(free.nrmse(split..data.len(), 50..data.len()).is_finite());
}

#[test]
fn noise_and_no_direct_inputs_are_seeded_and_recorded() {
    let data = synthetic::goal_seeking(1500, 4);
    let options = TrainOptions {
        feedback_noise: 0.05,
        input_noise: 0.1,
        direct_inputs: false,
        noise_seed: 9,
        ..Default::default()
    };
    let a = train_module(ModuleKind::GoalSeeking, &data, &small(40, Scheme::NormalF32), &options, &Progress::hidden())
        .unwrap();
    let b = train_module(ModuleKind::GoalSeeking, &data, &small(40, Scheme::NormalF32), &options, &Progress::hidden())
        .unwrap();
    assert_eq!(a.esn.to_blob(), b.esn.to_blob(), "same seed, same bits");
    assert!(a.esn.readout().w_u.iter().all(|&w| w == 0.0));
    let rec = a.esn.training();
    assert_eq!(rec.option("direct_inputs"), Some("no"));
    assert_eq!(rec.option("feedback_noise"), Some("0.05"));
    let c = train_module(
        ModuleKind::GoalSeeking,
        &data,
        &small(40, Scheme::NormalF32),
        &TrainOptions { noise_seed: 10, ..options },
        &Progress::hidden(),
    )
    .unwrap();
    assert_ne!(a.esn.to_blob(), c.esn.to_blob(), "another noise seed, other weights");
}

#[test]
fn scm_with_teacher_speeds_is_flagged_degenerate() {
    let oa = synthetic::obstacle_avoidance(1500, 5);
    let gs = synthetic::goal_seeking(1500, 6);
    for fill in [1.0, 0.0] {
        let t = train_scm(
            ScmData::Primitives { oa: &oa, gs: &gs },
            &small(80, Scheme::NormalF32),
            &TrainOptions::default(),
            &ScmOptions { fill: Fill::Constant(fill), ..Default::default() },
            None,
            &Progress::hidden(),
        )
        .unwrap();
        println!(
            "S&CM fill {fill}: val {:.4}, speed-inputs baseline {:.5}",
            t.trained.report.nrmse_validation, t.speed_inputs_nrmse
        );
        assert!(t.speed_inputs_nrmse < 0.01, "the fixed sum y_OA + y_GS − fill fits exactly");
        let warning = t.degenerate.expect("flagged");
        assert!(warning.contains("DEGENERATE"));
        assert_eq!(t.trained.esn.training().option("degenerate"), Some("yes"));
        assert_eq!(t.trained.esn.training().option("fill"), Some(if fill == 1.0 { "1" } else { "0" }));
    }
}

#[test]
fn scm_with_module_speeds_is_not_degenerate() {
    let oa = synthetic::obstacle_avoidance(1500, 5);
    let gs = synthetic::goal_seeking(1500, 6);
    let p = Progress::hidden();
    let opt = TrainOptions::default();
    let oa_m = train_module(ModuleKind::ObstacleAvoidance, &oa, &small(40, Scheme::NormalF32), &opt, &p).unwrap().esn;
    let gs_m = train_module(ModuleKind::GoalSeeking, &gs, &small(40, Scheme::NormalF32), &opt, &p).unwrap().esn;
    let layer = modrc_tools::scm::FirstLayer { oa: &oa_m, gs: &gs_m };
    let scm =
        ScmOptions { fill: Fill::Module, speed_source: modrc_tools::scm::SpeedSource::Modules, ..Default::default() };
    let t = train_scm(
        ScmData::Primitives { oa: &oa, gs: &gs },
        &small(60, Scheme::NormalF32),
        &TrainOptions { input_noise: 0.05, ..opt },
        &scm,
        Some(layer),
        &p,
    )
    .unwrap();
    println!(
        "S&CM modules: val {:.4}, speed-inputs baseline {:.4}",
        t.trained.report.nrmse_validation, t.speed_inputs_nrmse
    );
    assert!(t.speed_inputs_nrmse > 0.05 && t.degenerate.is_none());
    assert_eq!(t.trained.esn.training().option("speed_source"), Some("modules"));
}

/// Held-out bounds on the simulator's own demonstrations at 100 neurons and 4000 samples. The OA
/// teacher remembers an escape turn the inputs do not show, so OA is the harder module: its
/// teacher-forced NRMSE must stay below the bound, and its free-run NRMSE (errors compound through
/// `y_prev`) must beat the linear fit on the distances alone, which has no feedback to go wrong.
const SIM_OA_VALIDATION: f64 = 0.6;
const SIM_GS_BOUND: f64 = 0.05;

#[test]
fn modules_learn_the_simulator_teachers() {
    let p = Progress::hidden();
    let oa = modrc_tools::record::record(ModuleKind::ObstacleAvoidance, "oa-train", 4000, 1, &p).unwrap();
    let t =
        train_module(ModuleKind::ObstacleAvoidance, &oa, &small(100, Scheme::NormalF32), &TrainOptions::default(), &p)
            .unwrap();
    let r = &t.report;
    println!(
        "sim OA: train {:.4} val {:.4} free {:.4}, inputs alone {:.4}",
        r.nrmse_train, r.nrmse_validation, r.nrmse_free_run, r.baselines[0].nrmse_validation
    );
    assert!(r.nrmse_validation < SIM_OA_VALIDATION, "{r:?}");
    assert!(r.nrmse_free_run < r.baselines[0].nrmse_validation, "free run beats the inputs alone: {r:?}");
    let gs = modrc_tools::record::record(ModuleKind::GoalSeeking, "gs-train", 4000, 2, &p).unwrap();
    assert!(gs.samples.iter().any(|s| s.event.contains("catch")), "the GS teacher catches targets");
    let t = train_module(ModuleKind::GoalSeeking, &gs, &small(100, Scheme::NormalF32), &TrainOptions::default(), &p)
        .unwrap();
    let r = &t.report;
    println!("sim GS: train {:.4} val {:.4} free {:.4}", r.nrmse_train, r.nrmse_validation, r.nrmse_free_run);
    assert!(r.nrmse_validation < SIM_GS_BOUND && r.nrmse_free_run < SIM_GS_BOUND, "{r:?}");
}
