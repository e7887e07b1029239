//! Dataset aggregation (DAgger) for the OA module and the S&CM: the learner drives, the teacher
//! labels.
//!
//! A module trained on the teacher's own demonstration meets, in closed loop, readings the teacher
//! never produced: its small errors carry it closer to walls than the teacher ever goes, and there
//! its output is a guess. [`train_with_dagger`] fixes that where it arises. It drives the robot
//! in the training arena with a mixture — each step the teacher's command with probability
//! [`DaggerOptions::teacher_share`], else the trained module's — labels every reading with the
//! teacher's command for it, appends those rows to the demonstration and retrains, `iterations`
//! times (Ross et al.'s DAgger with a fixed β). The teacher runs on the learner's observation
//! stream, so its labels are right for what the robot sees if they depend on the readings alone
//! (`OaTeacher::WallFollower`, `OaTeacher::Smooth`) or on memory of those readings.
//!
//! [`train_scm_with_dagger`] does the same for the S&CM of the demonstrated construction: the
//! whole hierarchy drives in `scm-train`, the [`RedSwitch`] teacher labels, and each of the
//! learner's runs becomes one more episode of the switch demonstration.

use modrc_core::rng::{mix64, SplitMix64};
use modrc_core::teacher::{RedSeeker, RedSwitch, RedSwitchParams};
use modrc_core::{Controller, ModuleKind};
use modrc_sim::{Arena, SimConfig, Simulation};

use crate::dataset::Dataset;
use crate::dyn_esn::{DynHierarchy, DynModuleController};
use crate::error::ToolError;
use crate::progress::Progress;
use crate::record::{resolve_arena, sample_of, OaTeacher, SensorModel};
use crate::scm::{demonstrated_sequence, train_scm, FirstLayer, ScmData, ScmOptions, ScmTrained};
use crate::train::{train_module, ReservoirOverrides, Sequence, TrainOptions, Trained};

/// How the learner's own runs are collected.
#[derive(Clone, Debug, PartialEq)]
pub struct DaggerOptions {
    /// Rounds of drive, label, retrain (0 = plain training).
    pub iterations: usize,
    /// Control steps the learner drives per round.
    pub steps: usize,
    /// Arena of the learner's runs (a built-in name or a TOML file): the training arena.
    pub arena: String,
    /// The teacher that labels them (for the S&CM, the avoidance half of its switch teacher).
    pub teacher: OaTeacher,
    /// The S&CM's switch teacher over [`DaggerOptions::teacher`] (S&CM only).
    pub switch: RedSwitchParams,
    /// Probability that a step executes the teacher's command instead of the module's (β).
    pub teacher_share: f64,
    /// The simulator's robot and sensor models.
    pub sim: SimConfig,
    /// Seed of the learner's runs: round `i` simulates with `seed + 1 + i`, and the choice of who
    /// drives each step is drawn from it too.
    pub seed: u64,
}

/// The β that `train oa --dagger` and the exploring OA recipe use: half the steps the teacher drives
/// (with β = 0 the 100-neuron module stalled more; see `docs/oa-teacher.md`).
pub const TEACHER_SHARE: f64 = 0.5;

/// Trains the OA module on `data`, then runs [`DaggerOptions::iterations`] rounds of aggregation.
/// Returns the last module and the aggregated dataset.
pub fn train_with_dagger(
    data: &Dataset,
    reservoir: &ReservoirOverrides,
    options: &TrainOptions,
    dagger: &DaggerOptions,
    progress: &Progress,
) -> Result<(Trained, Dataset), ToolError> {
    let kind = ModuleKind::ObstacleAvoidance;
    let (arena, mut coin) = start(dagger)?;
    let mut aggregated = data.clone();
    let mut trained = train_module(kind, &aggregated, reservoir, options, progress)?;
    for round in 0..dagger.iterations {
        let mut learner = DynModuleController::new(trained.esn.clone())?;
        let mut teacher = dagger.teacher.controller(SensorModel::of(&dagger.sim));
        let run = learner_run(&arena, dagger, round, &mut teacher, &mut learner, &mut coin)?;
        aggregated.samples.extend(run.samples);
        trained = train_module(kind, &aggregated, reservoir, options, progress)?;
    }
    Ok((trained, aggregated))
}

/// Trains the S&CM on the switch demonstration `demo` by the demonstrated construction over the
/// first layer `layer`, then runs [`DaggerOptions::iterations`] rounds in which the whole
/// hierarchy drives (each step the switch teacher's command with probability
/// [`DaggerOptions::teacher_share`]) and [`RedSwitch`] over [`DaggerOptions::teacher`] labels.
/// `scm` must select the demonstrated construction. Returns the last S&CM and the episodes it
/// was trained on (the demonstration first).
pub fn train_scm_with_dagger(
    demo: &Dataset,
    reservoir: &ReservoirOverrides,
    options: &TrainOptions,
    scm: &ScmOptions,
    layer: FirstLayer<'_>,
    dagger: &DaggerOptions,
    progress: &Progress,
) -> Result<(ScmTrained, Vec<Dataset>), ToolError> {
    let (arena, mut coin) = start(dagger)?;
    let mut episodes = vec![demo.clone()];
    // Each episode's first-layer outputs are computed once, not again in every later round.
    let mut sequences = vec![demonstrated_sequence(demo, layer)?];
    let train = |sequences: &[Sequence]| {
        train_scm(ScmData::SwitchSequences(sequences), reservoir, options, scm, Some(layer), progress)
    };
    let mut trained = train(&sequences)?;
    for round in 0..dagger.iterations {
        let mut learner = DynHierarchy::new(layer.oa.clone(), layer.gs.clone(), trained.trained.esn.clone())?;
        let mut teacher = RedSwitch::new(
            dagger.teacher.controller(SensorModel::of(&dagger.sim)),
            RedSeeker::default(),
            dagger.switch,
        );
        let run = learner_run(&arena, dagger, round, &mut teacher, &mut learner, &mut coin)?;
        sequences.push(demonstrated_sequence(&run, layer)?);
        episodes.push(run);
        trained = train(&sequences)?;
    }
    Ok((trained, episodes))
}

/// Checks the options; the arena and the coin that picks who drives each step.
fn start(dagger: &DaggerOptions) -> Result<(Arena, SplitMix64), ToolError> {
    if !(0.0..=1.0).contains(&dagger.teacher_share) {
        return Err(ToolError::Options(format!(
            "DAgger's teacher share must lie in 0..1, not {}",
            dagger.teacher_share
        )));
    }
    Ok((resolve_arena(&dagger.arena)?, SplitMix64::new(mix64(dagger.seed ^ 0xDA66_E500))))
}

/// One round: [`DaggerOptions::steps`] control steps in `arena` driven by the teacher or the
/// learner (drawn per step from `coin`), every row labelled with the teacher's command.
fn learner_run(
    arena: &Arena,
    dagger: &DaggerOptions,
    round: usize,
    teacher: &mut dyn Controller,
    learner: &mut dyn Controller,
    coin: &mut SplitMix64,
) -> Result<Dataset, ToolError> {
    let mut sim = Simulation::with_config(arena, dagger.seed.wrapping_add(1 + round as u64), dagger.sim)?;
    let mut run = Dataset { samples: Vec::with_capacity(dagger.steps), sensors: SensorModel::of(&dagger.sim) };
    for k in 0..dagger.steps {
        let observation = sim.observe();
        let fail = |who: &str, e: modrc_core::ControlError| {
            ToolError::Simulation(format!("DAgger round {round}, step {k}: the {who} failed: {e}"))
        };
        let label = teacher.control(&observation).map_err(|e| fail("teacher", e))?;
        let own = learner.control(&observation).map_err(|e| fail("learner", e))?;
        let executed = if f64::from(coin.next_unit()) < dagger.teacher_share { label } else { own };
        let mut sample = sample_of(&sim.step(executed));
        (sample.left_steps_s, sample.right_steps_s) = (label.left, label.right);
        run.samples.push(sample);
    }
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{assert_labelled_by, record_with, RecordOptions};

    #[test]
    fn aggregates_the_learners_runs_labelled_by_the_teacher() {
        let p = Progress::hidden();
        let options = RecordOptions { oa_teacher: OaTeacher::WallFollower, ..RecordOptions::default() };
        let data = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 1500, 2, &options, &p).unwrap();
        let reservoir = ReservoirOverrides { neurons: Some(40), seed: 3, ..ReservoirOverrides::default() };
        let dagger = DaggerOptions {
            iterations: 2,
            steps: 500,
            arena: "oa-train".into(),
            teacher: OaTeacher::WallFollower,
            switch: RedSwitchParams::DEFAULT,
            teacher_share: TEACHER_SHARE,
            sim: SimConfig::default(),
            seed: 9,
        };
        let fit = TrainOptions::default();
        let (trained, aggregated) = train_with_dagger(&data, &reservoir, &fit, &dagger, &p).unwrap();
        assert_eq!(aggregated.samples.len(), 1500 + 2 * 500);
        assert_eq!(aggregated.samples[..1500], data.samples[..], "the demonstration comes first, unchanged");
        assert_labelled_by(
            &aggregated.samples[1500..],
            &mut OaTeacher::WallFollower.controller(SensorModel::SingleRay),
        );
        let (again, _) = train_with_dagger(&data, &reservoir, &fit, &dagger, &p).unwrap();
        assert_eq!(trained.esn.to_blob(), again.esn.to_blob(), "seeded: the same bits");
        let plain = train_module(ModuleKind::ObstacleAvoidance, &data, &reservoir, &fit, &p).unwrap();
        assert_ne!(plain.esn.to_blob(), trained.esn.to_blob(), "the rounds change the module");
        let bad = DaggerOptions { teacher_share: 1.5, ..dagger };
        let err = train_with_dagger(&data, &reservoir, &fit, &bad, &p).unwrap_err();
        assert!(err.to_string().contains("teacher share"), "{err}");
    }

    #[test]
    fn the_scm_rounds_add_the_hierarchys_runs_labelled_by_the_switch_teacher() {
        use crate::scm::{Construction, SpeedSource};
        let p = Progress::hidden();
        let small = |n, seed| ReservoirOverrides { neurons: Some(n), seed, ..ReservoirOverrides::default() };
        let fit = TrainOptions::default();
        let record = |kind, arena, steps| {
            let options = RecordOptions { oa_teacher: OaTeacher::WallFollower, ..RecordOptions::default() };
            record_with(kind, arena, steps, 2, &options, &p).unwrap()
        };
        let oa_data = record(ModuleKind::ObstacleAvoidance, "oa-train", 800);
        let oa = train_module(ModuleKind::ObstacleAvoidance, &oa_data, &small(30, 1), &fit, &p).unwrap().esn;
        let gs_data = record(ModuleKind::GoalSeeking, "gs-train", 800);
        let gs = train_module(ModuleKind::GoalSeeking, &gs_data, &small(30, 2), &fit, &p).unwrap().esn;
        let demo = record(ModuleKind::SwitchCombination, "scm-train", 3000);
        let scm = ScmOptions {
            speed_source: SpeedSource::Modules,
            construction: Construction::Demonstrated,
            ..ScmOptions::default()
        };
        let dagger = DaggerOptions {
            iterations: 2,
            steps: 3000,
            arena: "scm-train".into(),
            teacher: OaTeacher::WallFollower,
            switch: RedSwitchParams::DEFAULT,
            teacher_share: TEACHER_SHARE,
            sim: SimConfig::default(),
            seed: 5,
        };
        let layer = FirstLayer { oa: &oa, gs: &gs };
        let train = |d: &DaggerOptions| train_scm_with_dagger(&demo, &small(40, 3), &fit, &scm, layer, d, &p);
        let (trained, episodes) = train(&dagger).unwrap();
        assert_eq!(episodes.len(), 3, "the demonstration and one run per round");
        assert_eq!(episodes[0].samples, demo.samples, "the demonstration comes first, unchanged");
        for run in &episodes[1..] {
            assert_eq!(run.len(), 3000);
            let mut teacher = RedSwitch::new(
                OaTeacher::WallFollower.controller(SensorModel::SingleRay),
                RedSeeker::default(),
                dagger.switch,
            );
            assert_labelled_by(&run.samples, &mut teacher);
            assert!(run.samples.iter().any(|s| s.camera.iter().any(|&c| c > 0.0)), "the red period is in each run");
        }
        assert_ne!(episodes[1].samples, episodes[2].samples, "each round drives a new S&CM");
        let (again, _) = train(&dagger).unwrap();
        assert_eq!(trained.trained.esn.to_blob(), again.trained.esn.to_blob(), "seeded: the same bits");
        // The rounds' kept first-layer outputs give the bits of training on the episodes afresh.
        let afresh = train_scm(ScmData::Switch(&episodes), &small(40, 3), &fit, &scm, Some(layer), &p).unwrap();
        assert_eq!(afresh.trained.esn.to_blob(), trained.trained.esn.to_blob(), "the same bits as from the episodes");
        let plain = train_scm(ScmData::Switch(std::slice::from_ref(&demo)), &small(40, 3), &fit, &scm, Some(layer), &p);
        assert_ne!(plain.unwrap().trained.esn.to_blob(), trained.trained.esn.to_blob(), "the rounds change the S&CM");
        let err = train(&DaggerOptions { teacher_share: f64::NAN, ..dagger }).unwrap_err();
        assert!(err.to_string().contains("teacher share"), "{err}");
    }
}
