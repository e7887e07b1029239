//! Recording a teacher's demonstration in the simulator (`modrc record`, §IV, Fig. 4).
//!
//! The teacher (an [`OaTeacher`] for OA, [`BraitenbergAvoidance`] by default; [`RedSeeker`] for
//! GS; for the S&CM, [`RedSwitch`] over both) drives the robot in its training arena (`oa-train`:
//! a cube moved at random moments; `gs-train`: the red object moved on each catch; `scm-train`:
//! the OA room with red periods) or in any built-in or TOML arena; every control step becomes one
//! dataset row: the senses at the start of the step, the speeds the teacher chose, and what the
//! supervisor did.
//!
//! With [`ActionNoise`] the robot executes the teacher's command plus seeded, time-correlated
//! noise while the row keeps the teacher's own command as the label (DART-style noise
//! injection): the demonstration then also shows how the teacher recovers from the near misses a
//! slightly wrong imitation drives into. It only makes sense for a memoryless teacher, whose label
//! depends on the readings alone.

use std::path::Path;

use modrc_core::normalise::MAX_WHEEL_SPEED;
use modrc_core::rng::{mix64, SplitMix64};
use modrc_core::teacher::{
    AnyAvoidance, BraitenbergAvoidance, RedSeeker, RedSwitch, RedSwitchParams, SmoothAvoidance, WallFollower,
    WallFollowerParams,
};
use modrc_core::{Controller, ModuleKind, WheelSpeeds};
use modrc_sim::sensors::DistanceSensorSpec;
use modrc_sim::trace::{EventKind, StepRecord};
use modrc_sim::{builtin, Arena, SimConfig, Simulation};

use crate::dataset::{Dataset, Sample};
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::progress::Progress;

/// A built-in arena by name, a seeded random room (`room-<seed>`, [`modrc_sim::rooms`]), or an
/// arena TOML file by path.
pub fn resolve_arena(name: &str) -> Result<Arena, ToolError> {
    if let Ok(arena) = builtin::arena(name) {
        return Ok(arena);
    }
    if let Some(seed) = modrc_sim::rooms::seed_of(name) {
        return room(seed);
    }
    let path = Path::new(name);
    if path.is_file() {
        return Arena::from_file(path).map_err(|e| ToolError::Arena { name: name.to_owned(), message: e.to_string() });
    }
    Err(ToolError::UnknownArena { name: name.to_owned(), known: builtin::names().collect::<Vec<_>>().join(", ") })
}

/// The seeded random room `room-<seed>` ([`modrc_sim::rooms`]).
pub fn room(seed: u64) -> Result<Arena, ToolError> {
    modrc_sim::rooms::room(seed).map_err(|e| ToolError::Arena {
        name: format!("{}{seed}", modrc_sim::rooms::ROOM_PREFIX),
        message: e.to_string(),
    })
}

/// The dataset row of one trace step.
pub fn sample_of(record: &StepRecord) -> Sample {
    let mut events: Vec<String> = record
        .events
        .iter()
        .map(|e| match &e.kind {
            EventKind::Catch { target, .. } => format!("catch:{target}"),
            EventKind::Placed { object, .. } => format!("placed:{object}"),
            EventKind::Removed { object } => format!("removed:{object}"),
            EventKind::Deferred { object } => format!("deferred:{object}"),
        })
        .collect();
    if record.collision.is_some() {
        events.insert(0, "collision".into());
    }
    Sample {
        time_s: record.time,
        x_m: record.pose.position.x,
        y_m: record.pose.position.y,
        heading_rad: record.pose.heading,
        distances: record.distances,
        camera: record.camera,
        left_steps_s: record.speeds.left,
        right_steps_s: record.speeds.right,
        event: events.join(";"),
    }
}

/// Which controller demonstrates obstacle avoidance (`docs/oa-teacher.md` compares them); also
/// the `--teacher` value of `record`, `train` and `run`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum OaTeacher {
    /// `BraitenbergAvoidance`: remembers its turn direction (the default).
    #[default]
    Braitenberg,
    /// `SmoothAvoidance`: memoryless and smooth, reacts early.
    Smooth,
    /// `WallFollower`: memoryless, reacts late and follows walls on its left.
    WallFollower,
}

/// The distance sensors' model (`modrc_sim::sensors`); the `--sensors` value of `record`, `train`
/// (its DAgger runs) and `run`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SensorModel {
    /// The paper's eight single rays (the default; a thin board's tip can fall between them).
    #[default]
    SingleRay,
    /// Each sensor the mean of 7 rays over ±10° (`DistanceSensorSpec::CONE`).
    Cone,
    /// Each sensor the nearest surface in a lobe of 9 rays over ±30° (`DistanceSensorSpec::LOBE`).
    Lobe,
    /// The paper's single rays, but the forward sensor reads the strip the body sweeps, with 9
    /// parallel rays across its width (`DistanceSensorSpec::FRONT_STRIP`); the wall follower
    /// follows walls from farther off with it (`WallFollowerParams::WIDE_FOLLOW_GATE`).
    FrontStrip,
}

impl SensorModel {
    /// The sensors' specification.
    pub fn spec(self) -> DistanceSensorSpec {
        match self {
            Self::SingleRay => DistanceSensorSpec::PAPER,
            Self::Cone => DistanceSensorSpec::CONE,
            Self::Lobe => DistanceSensorSpec::LOBE,
            Self::FrontStrip => DistanceSensorSpec::FRONT_STRIP,
        }
    }

    /// The model whose sensors `sim` has (noise aside); single rays if none is (as for a blob
    /// that records none).
    pub fn of(sim: &SimConfig) -> Self {
        let noise_free = DistanceSensorSpec { noise_std: 0.0, ..sim.sensors };
        <Self as clap::ValueEnum>::value_variants().iter().copied().find(|m| m.spec() == noise_free).unwrap_or_default()
    }

    /// The wall follower's parameters for these sensors: the defaults, except that a forward
    /// strip follows a wall from farther off ([`WallFollowerParams::WIDE_FOLLOW_GATE`]).
    pub const fn wall_follower(self) -> WallFollowerParams {
        match self {
            Self::SingleRay | Self::Cone | Self::Lobe => WallFollowerParams::DEFAULT,
            Self::FrontStrip => WallFollowerParams::WIDE_FOLLOW_GATE,
        }
    }

    /// The default simulator with these sensors.
    pub fn sim(self) -> SimConfig {
        SimConfig { sensors: self.spec(), ..SimConfig::default() }
    }

    /// The `--sensors` value naming this model.
    pub const fn name(self) -> &'static str {
        match self {
            Self::SingleRay => "single-ray",
            Self::Cone => "cone",
            Self::Lobe => "lobe",
            Self::FrontStrip => "front-strip",
        }
    }

    /// `esn` with this model recorded in its training options as `sensors=NAME`, unless it is
    /// the paper's single rays (so the paper's blobs stay as they are; no record means single
    /// rays or unknown).
    pub fn recorded_in(self, esn: DynEsn) -> DynEsn {
        if self == Self::SingleRay || esn.training().option(SENSORS_KEY).is_some() {
            return esn;
        }
        let options = format!("{} {SENSORS_KEY}={}", esn.training().options, self.name());
        esn.with_options(options.trim_start().to_owned())
    }

    /// The model recorded in a module's training options by [`Self::recorded_in`], if any.
    pub fn recorded_for(esn: &DynEsn) -> Result<Option<Self>, ToolError> {
        let Some(name) = esn.training().option(SENSORS_KEY) else { return Ok(None) };
        <Self as clap::ValueEnum>::from_str(name, false)
            .map(Some)
            .map_err(|_| ToolError::Options(format!("the blob records an unknown sensor model `{SENSORS_KEY}={name}`")))
    }

    /// The sensors to run `blobs` with: `given` (`--sensors`) if any, else those the blobs record,
    /// else single rays. Fails if the blobs disagree, or one records other sensors than `given`.
    pub fn for_blobs(given: Option<Self>, blobs: &[(&Path, &DynEsn)]) -> Result<Self, ToolError> {
        Self::for_inputs(given, blobs, &[])
    }

    /// The sensors to train or run with on `blobs` and `datasets` (what each was trained or
    /// recorded with): `given` (`--sensors`) if any, else those they record, else single rays.
    /// Fails if two of them disagree, or one records other sensors than `given`. A blob or
    /// dataset that records none (the paper's single rays, or made before sensors were recorded)
    /// agrees with any.
    pub fn for_inputs(
        given: Option<Self>,
        blobs: &[(&Path, &DynEsn)],
        datasets: &[(&Path, &Dataset)],
    ) -> Result<Self, ToolError> {
        let mut records = Vec::with_capacity(blobs.len() + datasets.len());
        for (path, esn) in blobs {
            records.push((path.display().to_string(), "trained", Self::recorded_for(esn)?));
        }
        for (path, data) in datasets {
            let recorded = (data.sensors != Self::SingleRay).then_some(data.sensors);
            records.push((path.display().to_string(), "recorded", recorded));
        }
        let mut chosen: Option<(Self, String)> = given.map(|g| (g, "--sensors".to_owned()));
        for (name, made, recorded) in records {
            let Some(recorded) = recorded else { continue };
            match &chosen {
                Some((model, from)) if *model != recorded => {
                    return Err(ToolError::Options(format!(
                        "{name} was {made} with --sensors {}, but {from} says {}: use one sensor model throughout",
                        recorded.name(),
                        model.name()
                    )))
                }
                Some(_) => {}
                None => chosen = Some((recorded, name)),
            }
        }
        Ok(chosen.map_or(Self::SingleRay, |(model, _)| model))
    }
}

/// The training-options key under which a blob records its sensor model.
const SENSORS_KEY: &str = "sensors";

/// The switch teacher's search turn while no red is in view; the `--search` value of `reproduce`,
/// `record scm`, `train scm --dagger` and `run --controller teacher-switch`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchTurn {
    /// One share of goal seeking everywhere, 0.1 (the default; `RedSwitchParams::DEFAULT`).
    #[default]
    Constant,
    /// 0.2 along a wall on the left, 0.06 in the open (`RedSwitchParams::WALL_GATED_SEARCH`).
    WallGated,
}

impl SearchTurn {
    /// The switch teacher's parameters with this search turn.
    pub fn switch(self) -> RedSwitchParams {
        match self {
            Self::Constant => RedSwitchParams::DEFAULT,
            Self::WallGated => RedSwitchParams::WALL_GATED_SEARCH,
        }
    }
}

impl OaTeacher {
    /// A fresh teacher with its parameters for `sensors` (the defaults, except the wall
    /// follower's [`SensorModel::wall_follower`]).
    pub fn controller(self, sensors: SensorModel) -> AnyAvoidance {
        match self {
            Self::Braitenberg => AnyAvoidance::Braitenberg(BraitenbergAvoidance::default()),
            Self::Smooth => AnyAvoidance::Smooth(SmoothAvoidance::default()),
            Self::WallFollower => AnyAvoidance::WallFollower(WallFollower::new(sensors.wall_follower())),
        }
    }
}

/// Seeded noise added to the executed wheel speeds while recording; the label stays the
/// teacher's command. Forward and turn components are independent Ornstein–Uhlenbeck processes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActionNoise {
    /// Stationary standard deviation of each component, steps/s (0 = none).
    pub std_steps_s: f32,
    /// Correlation time, s.
    pub correlation_s: f32,
}

impl ActionNoise {
    /// No noise: the robot executes the teacher's command.
    pub const NONE: Self = Self { std_steps_s: 0.0, correlation_s: 1.0 };

    /// The setting measured in `docs/oa-teacher.md` for [`OaTeacher::WallFollower`]: σ = 60
    /// steps/s, correlated over 1 s.
    pub const RECOVERY: Self = Self { std_steps_s: 60.0, correlation_s: 1.0 };

    fn validate(&self) -> Result<(), ToolError> {
        let ok = self.std_steps_s.is_finite()
            && self.std_steps_s >= 0.0
            && self.correlation_s.is_finite()
            && self.correlation_s > 0.0;
        if ok {
            Ok(())
        } else {
            Err(ToolError::Options(format!(
                "action noise needs a finite σ ≥ 0 and a correlation time > 0 (got σ {} steps/s, {} s)",
                self.std_steps_s, self.correlation_s
            )))
        }
    }
}

/// Everything that shapes a recording besides arena, length and seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordOptions {
    /// The OA teacher (for OA, and the avoidance half of the S&CM's switch teacher).
    pub oa_teacher: OaTeacher,
    /// The S&CM's switch teacher (S&CM only).
    pub switch: RedSwitchParams,
    /// Noise on the executed speeds.
    pub action_noise: ActionNoise,
    /// The simulator's robot and sensor models.
    pub sim: SimConfig,
}

impl Default for RecordOptions {
    /// The default teacher without action noise.
    fn default() -> Self {
        Self {
            oa_teacher: OaTeacher::default(),
            switch: RedSwitchParams::DEFAULT,
            action_noise: ActionNoise::NONE,
            sim: SimConfig::default(),
        }
    }
}

/// Runs the default teacher of `kind` for `steps` control steps in `arena` (a name or a file).
pub fn record(
    kind: ModuleKind,
    arena: &str,
    steps: usize,
    seed: u64,
    progress: &Progress,
) -> Result<Dataset, ToolError> {
    record_with(kind, arena, steps, seed, &RecordOptions::default(), progress)
}

/// Runs the teacher of `kind` chosen by `options` for `steps` control steps in `arena`.
pub fn record_with(
    kind: ModuleKind,
    arena: &str,
    steps: usize,
    seed: u64,
    options: &RecordOptions,
    progress: &Progress,
) -> Result<Dataset, ToolError> {
    options.action_noise.validate()?;
    let arena = resolve_arena(arena)?;
    let sensors = SensorModel::of(&options.sim);
    let mut teacher: Box<dyn Controller> = match kind {
        ModuleKind::ObstacleAvoidance => Box::new(options.oa_teacher.controller(sensors)),
        ModuleKind::GoalSeeking => Box::new(RedSeeker::default()),
        ModuleKind::SwitchCombination => {
            Box::new(RedSwitch::new(options.oa_teacher.controller(sensors), RedSeeker::default(), options.switch))
        }
    };
    let mut sim = Simulation::with_config(&arena, seed, options.sim)?;
    let mut noise = OrnsteinUhlenbeck::new(options.action_noise, sim.config().robot.control_step, seed);
    let bar = progress.bar(steps as u64, &format!("recording {kind} in {}", arena.name));
    let mut samples = Vec::with_capacity(steps);
    for k in 0..steps {
        let observation = sim.observe();
        let speeds = teacher
            .control(&observation)
            .map_err(|e| ToolError::Simulation(format!("the {kind} teacher failed at step {k}: {e}")))?;
        let executed = noise.perturb(speeds);
        let mut sample = sample_of(&sim.step(executed));
        (sample.left_steps_s, sample.right_steps_s) = (speeds.left, speeds.right);
        samples.push(sample);
        if k % 500 == 499 {
            bar.inc(500);
        }
    }
    bar.finish_and_clear();
    Ok(Dataset { samples, sensors: SensorModel::of(&options.sim) })
}

/// Two independent Ornstein–Uhlenbeck processes (forward, turn) sampled every control step.
struct OrnsteinUhlenbeck {
    rng: SplitMix64,
    std: f32,
    decay: f32,
    forward: f32,
    turn: f32,
}

impl OrnsteinUhlenbeck {
    fn new(noise: ActionNoise, control_step_s: f64, seed: u64) -> Self {
        let decay = libm::expf(-(control_step_s as f32) / noise.correlation_s);
        Self { rng: SplitMix64::new(mix64(seed ^ 0xAC71_0A5E)), std: noise.std_steps_s, decay, forward: 0.0, turn: 0.0 }
    }

    /// `speeds` plus the next noise sample, limited to ±[`MAX_WHEEL_SPEED`]; unchanged without noise.
    fn perturb(&mut self, speeds: WheelSpeeds) -> WheelSpeeds {
        if self.std == 0.0 {
            return speeds;
        }
        let innovation = self.std * (1.0 - self.decay * self.decay).sqrt();
        self.forward = self.decay * self.forward + innovation * self.rng.next_normal();
        self.turn = self.decay * self.turn + innovation * self.rng.next_normal();
        WheelSpeeds::new(speeds.left + self.forward - self.turn, speeds.right + self.forward + self.turn)
            .limited(MAX_WHEEL_SPEED)
    }
}

/// Asserts that every sample's label is `teacher`'s command on that sample's own senses, in order.
#[cfg(test)]
pub(crate) fn assert_labelled_by(samples: &[Sample], teacher: &mut dyn Controller) {
    for (k, s) in samples.iter().enumerate() {
        let label = teacher.control(&modrc_core::Observation { distances: s.distances, camera: s.camera });
        let label = label.unwrap_or_else(|e| panic!("row {k}: the teacher failed: {e}"));
        assert_eq!((label.left, label.right), (s.left_steps_s, s.right_steps_s), "row {k}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    fn module(options: &str) -> DynEsn {
        let def = modrc_core::ReservoirDef { neurons: 10, ..modrc_core::ReservoirDef::paper_oa(1) };
        let blob = crate::dyn_esn::tests::small_blob(ModuleKind::ObstacleAvoidance, def, 1);
        let esn = DynEsn::from_blob(&blob).unwrap();
        esn.with_options(options.into())
    }

    #[test]
    fn a_blob_records_other_sensors_than_the_papers_and_is_run_with_them() {
        let lobe = SensorModel::Lobe.recorded_in(module("fill=0"));
        assert_eq!(lobe.training().options, "fill=0 sensors=lobe");
        let read_back = DynEsn::from_blob(&lobe.to_blob()).unwrap();
        assert_eq!(SensorModel::recorded_for(&read_back).unwrap(), Some(SensorModel::Lobe));
        let single = SensorModel::SingleRay.recorded_in(module("fill=0"));
        assert_eq!(single.training().options, "fill=0", "the paper's blobs stay as they are");
        assert_eq!(SensorModel::recorded_for(&single).unwrap(), None);
        assert_eq!(SensorModel::Cone.recorded_in(lobe.clone()).training().options, "fill=0 sensors=lobe", "kept");

        let (a, b) = (Path::new("a.blob"), Path::new("b.blob"));
        let pick = |given, blobs: &[(&Path, &DynEsn)]| SensorModel::for_blobs(given, blobs);
        assert_eq!(pick(None, &[(a, &single)]).unwrap(), SensorModel::SingleRay);
        assert_eq!(pick(Some(SensorModel::Cone), &[(a, &single)]).unwrap(), SensorModel::Cone, "no record: as given");
        assert_eq!(pick(None, &[(a, &single), (b, &lobe)]).unwrap(), SensorModel::Lobe, "the record");
        assert_eq!(pick(Some(SensorModel::Lobe), &[(b, &lobe)]).unwrap(), SensorModel::Lobe);
        let e = pick(Some(SensorModel::SingleRay), &[(a, &single), (b, &lobe)]).unwrap_err().to_string();
        assert!(e.contains("b.blob was trained with --sensors lobe, but --sensors says single-ray"), "{e}");
        let cone = SensorModel::Cone.recorded_in(module(""));
        assert_eq!(cone.training().options, "sensors=cone");
        let e = pick(None, &[(b, &lobe), (a, &cone)]).unwrap_err().to_string();
        assert!(e.contains("a.blob was trained with --sensors cone, but b.blob says lobe"), "{e}");
        for model in SensorModel::value_variants() {
            let recorded = model.recorded_in(module(""));
            assert_eq!(SensorModel::recorded_for(&recorded).unwrap().unwrap_or_default(), *model, "{model:?}");
        }
        let strip = SensorModel::FrontStrip.recorded_in(module(""));
        assert_eq!(strip.training().options, "sensors=front-strip");
        // A dataset that names its sensors agrees with a blob or flag that names the same.
        let lobe_data = Dataset { sensors: SensorModel::Lobe, ..Dataset::default() };
        let (csv, plain) = (Path::new("d.csv"), Dataset::default());
        let inputs =
            |given, blobs: &[(&Path, &DynEsn)], data: &[(&Path, &Dataset)]| SensorModel::for_inputs(given, blobs, data);
        assert_eq!(inputs(None, &[], &[(csv, &lobe_data)]).unwrap(), SensorModel::Lobe);
        assert_eq!(inputs(Some(SensorModel::Cone), &[], &[(csv, &plain)]).unwrap(), SensorModel::Cone, "no record");
        assert_eq!(inputs(None, &[(b, &lobe)], &[(csv, &lobe_data)]).unwrap(), SensorModel::Lobe);
        let e = inputs(Some(SensorModel::Cone), &[], &[(csv, &lobe_data)]).unwrap_err().to_string();
        assert!(e.contains("d.csv was recorded with --sensors lobe, but --sensors says cone"), "{e}");
        let e = inputs(None, &[(a, &cone)], &[(csv, &lobe_data)]).unwrap_err().to_string();
        assert!(e.contains("d.csv was recorded with --sensors lobe, but a.blob says cone"), "{e}");
        let e = SensorModel::recorded_for(&module("sensors=sonar")).unwrap_err().to_string();
        assert!(e.contains("unknown sensor model `sensors=sonar`"), "{e}");
    }

    #[test]
    fn a_simulator_names_its_sensor_model_noise_aside() {
        for model in SensorModel::value_variants() {
            let noisy =
                SimConfig { sensors: DistanceSensorSpec { noise_std: 2.0, ..model.spec() }, ..SimConfig::default() };
            assert_eq!(SensorModel::of(&noisy), *model);
        }
        let odd = SimConfig {
            sensors: DistanceSensorSpec { max_range: 0.5, ..DistanceSensorSpec::LOBE },
            ..SimConfig::default()
        };
        assert_eq!(SensorModel::of(&odd), SensorModel::SingleRay, "no model: as a blob that records none");
        let p = Progress::hidden();
        let options = RecordOptions { sim: SensorModel::Lobe.sim(), ..RecordOptions::default() };
        let data = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 5, 1, &options, &p).unwrap();
        assert_eq!(data.sensors, SensorModel::Lobe, "a recording knows its sensors");
    }

    #[test]
    fn action_noise_moves_the_robot_but_not_the_labels() {
        let p = Progress::hidden();
        let options = RecordOptions { oa_teacher: OaTeacher::WallFollower, ..RecordOptions::default() };
        let clean = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 400, 3, &options, &p).unwrap();
        let noisy_options = RecordOptions { action_noise: ActionNoise::RECOVERY, ..options };
        let noisy = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 400, 3, &noisy_options, &p).unwrap();
        let again = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 400, 3, &noisy_options, &p).unwrap();
        assert_eq!(noisy.samples, again.samples, "seeded: the same bits");
        let last = |d: &Dataset| d.samples.last().map(|s| (s.x_m, s.y_m)).unwrap();
        assert_ne!(last(&clean), last(&noisy), "the noise changes the path");
        // Every label is the teacher's command on that row's readings.
        let mut teacher = WallFollower::default();
        assert_labelled_by(&noisy.samples, &mut teacher);
    }

    #[test]
    fn a_forward_strip_recording_is_labelled_by_the_wall_follower_with_the_wide_gate() {
        let p = Progress::hidden();
        let options = RecordOptions {
            oa_teacher: OaTeacher::WallFollower,
            sim: SensorModel::FrontStrip.sim(),
            ..RecordOptions::default()
        };
        let demo = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 1500, 3, &options, &p).unwrap();
        assert_labelled_by(&demo.samples, &mut WallFollower::new(WallFollowerParams::WIDE_FOLLOW_GATE));
        let mut default = WallFollower::default();
        let relabelled = demo.samples.iter().filter(|s| {
            let o = modrc_core::Observation { distances: s.distances, camera: s.camera };
            default.control(&o).is_ok_and(|y| (y.left, y.right) != (s.left_steps_s, s.right_steps_s))
        });
        assert!(relabelled.count() > 10, "the default gate would label rows beside a wall otherwise");
    }

    #[test]
    fn the_switch_demonstration_is_labelled_by_the_switch_teacher() {
        let p = Progress::hidden();
        let options = RecordOptions { oa_teacher: OaTeacher::WallFollower, ..RecordOptions::default() };
        let demo = record_with(ModuleKind::SwitchCombination, "scm-train", 2500, 2, &options, &p).unwrap();
        let mut teacher = RedSwitch::new(WallFollower::default(), RedSeeker::default(), RedSwitchParams::DEFAULT);
        assert_labelled_by(&demo.samples, &mut teacher);
        assert!(demo.samples[..1500].iter().all(|s| s.camera == [0.0; 8]), "no red before the first red period");
        assert!(demo.samples[1500..].iter().any(|s| s.camera.iter().any(|&c| c > 0.5)), "then red in view");
    }

    #[test]
    fn bad_action_noise_is_refused() {
        let p = Progress::hidden();
        for (std_steps_s, correlation_s) in [(-1.0, 1.0), (f32::NAN, 1.0), (60.0, 0.0)] {
            let options =
                RecordOptions { action_noise: ActionNoise { std_steps_s, correlation_s }, ..Default::default() };
            let err = record_with(ModuleKind::ObstacleAvoidance, "oa-train", 10, 1, &options, &p).unwrap_err();
            assert!(err.to_string().contains("action noise"), "{err}");
        }
    }
}
