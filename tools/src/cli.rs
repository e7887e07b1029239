//! The `modrc` command line: argument parsing (clap derive) and dispatch to the library.
//!
//! Every subcommand is a variant of [`Command`] with its own `Args` struct; [`run`] dispatches.
//! Adding a command is adding a variant, its args and one match arm.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand, ValueEnum};
use modrc_core::normalise::{InputMap, MAX_WHEEL_SPEED};
use modrc_core::teacher::{RedSwitchParams, WallFollowerParams};
use modrc_core::ModuleKind;

use crate::atomic::{read_bytes, write_bytes};
use crate::dagger::{train_scm_with_dagger, train_with_dagger, DaggerOptions, TEACHER_SHARE};
use crate::dataset::Dataset;
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::predict::{check_first_layer, predict, validation_fraction, write_prediction, Feedback, FirstLayerModules};
use crate::progress::Progress;
use crate::record::{ActionNoise, OaTeacher, RecordOptions, SearchTurn, SensorModel};
use crate::scm::{train_scm, Construction, Fill, FirstLayer, ScmData, ScmOptions, SpeedSource};
use crate::train::{log_grid, split_point, train_module, ReservoirOverrides, Scheme, TrainOptions, TrainReport};

/// Learning robot behaviours by demonstration with modular reservoir networks.
#[derive(Debug, Parser)]
#[command(name = "modrc", version, about, long_about = None)]
pub struct Cli {
    /// No progress bars and no summaries (errors and warnings still go to stderr).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a teacher in its training arena and write the demonstration dataset (CSV).
    Record(RecordArgs),
    /// Train a module (OA, GS, or the S&CM: Fig. 7, red-gated or demonstrated construction) and write its weight blob.
    #[command(subcommand)]
    Train(TrainCommand),
    /// Run a trained module open-loop over a dataset and write its outputs (CSV).
    Predict(PredictArgs),
    /// Export a trained module to a NumPy .npz archive.
    Export(ExportArgs),
    /// Show what a weight blob holds, after validating it.
    Inspect(InspectArgs),
    /// Drive the robot in closed loop with a teacher, a learned module, the hierarchy or the vector method.
    Run(crate::experiments::commands::RunArgs),
    /// Reproduce the paper end to end: datasets, training, Fig. 5, 8-10, Table I, report and plots.
    Reproduce(crate::experiments::commands::ReproduceArgs),
    /// Print a built-in arena's or a seeded random room's TOML source (list the names without one).
    Arena(ArenaArgs),
}

/// A teacher behaviour of §IV.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Behaviour {
    /// Obstacle avoidance (Braitenberg teacher, `oa-train` arena).
    Oa,
    /// Goal seeking (red-seeking teacher, `gs-train` arena).
    Gs,
    /// The S&CM's switch (`RedSwitch` over the OA teacher and the red seeker, `scm-train` arena),
    /// for `train scm --construction demonstrated`.
    Scm,
}

impl Behaviour {
    /// The module this behaviour trains.
    pub fn module(self) -> ModuleKind {
        match self {
            Self::Oa => ModuleKind::ObstacleAvoidance,
            Self::Gs => ModuleKind::GoalSeeking,
            Self::Scm => ModuleKind::SwitchCombination,
        }
    }
}

/// `modrc record`.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// Which teacher.
    pub behaviour: Behaviour,
    /// Control steps (64 ms each) to record.
    #[arg(long, default_value_t = 20_000)]
    pub steps: usize,
    /// Built-in arena name, seeded random room (`room-<seed>`) or TOML arena file (default: oa-train /
    /// gs-train / scm-train).
    #[arg(long)]
    pub arena: Option<String>,
    /// Seed of the run (sensor noise, random object moves).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output CSV (default: oa.csv / gs.csv / scm.csv).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// The OA teacher (default: braitenberg; `record oa` and `record scm`).
    #[arg(long, value_enum)]
    pub teacher: Option<OaTeacher>,
    /// σ of the noise added to the executed wheel speeds, steps/s; the labels stay the teacher's
    /// (e.g. 60 with `--teacher wall-follower`; `docs/oa-teacher.md`).
    #[arg(long, default_value_t = 0.0)]
    pub action_noise: f32,
    /// Correlation time of that noise, s.
    #[arg(long, default_value_t = 1.0)]
    pub action_noise_time: f32,
    /// The switch teacher's search and escape turns (`record scm` only).
    #[command(flatten)]
    pub switch: SwitchArgs,
    /// The distance sensors' model.
    #[arg(long, value_enum, default_value_t = SensorModel::SingleRay)]
    pub sensors: SensorModel,
}

/// `modrc train …`.
#[derive(Debug, Subcommand)]
pub enum TrainCommand {
    /// Obstacle avoidance on a recorded OA dataset (§IV-A).
    Oa(ModuleArgs),
    /// Goal seeking on a recorded GS dataset (§IV-B).
    Gs(ModuleArgs),
    /// The switch-and-combination module on the Fig. 7 construction of both datasets (§V), or on a
    /// demonstration of the switch (`--construction demonstrated --demo scm.csv`).
    Scm(ScmArgs),
}

/// Reservoir overrides of the paper's preset.
#[derive(Debug, Args, Clone)]
pub struct ReservoirArgs {
    /// Neurons (paper: OA 300, GS 800, S&CM 1200).
    #[arg(long)]
    pub neurons: Option<u32>,
    /// Leak rate λ of eq. (3) (paper: OA 0.5, GS and S&CM 0.9).
    #[arg(long)]
    pub leak: Option<f32>,
    /// Spectral radius of the recurrent matrix (paper: 0.9).
    #[arg(long)]
    pub spectral_radius: Option<f32>,
    /// Fraction of recurrent connections (paper: OA 0.9, GS and S&CM 0.8).
    #[arg(long)]
    pub connection_fraction: Option<f32>,
    /// Bias weight W_b^r (paper: S&CM 0.05, OA and GS none). Without a bias a reservoir started
    /// at rest is an odd function of its inputs; e.g. `--bias 1 --bias-fraction 0.5` for OA
    #[arg(long)]
    pub bias: Option<f32>,
    /// Fraction of neurons with the bias weight (paper: S&CM 1, OA and GS 0)
    #[arg(long)]
    pub bias_fraction: Option<f32>,
    /// Magnitude of the nonzero input weights (paper: 0.1).
    #[arg(long)]
    pub input_magnitude: Option<f32>,
    /// Weight scheme.
    #[arg(long, value_enum, default_value_t = Scheme::NormalF32)]
    pub scheme: Scheme,
    /// Seed of the reservoir's weights and of the training noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl ReservoirArgs {
    fn overrides(&self) -> ReservoirOverrides {
        ReservoirOverrides {
            neurons: self.neurons,
            leak_rate: self.leak,
            spectral_radius: self.spectral_radius,
            connection_fraction: self.connection_fraction,
            bias: self.bias,
            bias_fraction: self.bias_fraction,
            input_magnitude: self.input_magnitude,
            scheme: self.scheme,
            seed: self.seed,
        }
    }
}

/// How the readout is fitted.
#[derive(Debug, Args, Clone)]
pub struct FitArgs {
    /// Rows discarded at the start of each sequence.
    #[arg(long, default_value_t = 100)]
    pub washout: usize,
    /// Fraction of each sequence held out at its end for validation.
    #[arg(long, default_value_t = 0.2)]
    pub validation: f64,
    /// Candidate ridge values per sample, comma-separated (default: 9 values from 1e-8 to 1).
    #[arg(long, value_delimiter = ',')]
    pub ridges: Option<Vec<f64>>,
    /// Fix W_u = 0: the readout sees only the reservoir, y_prev and the bias.
    #[arg(long)]
    pub no_direct_inputs: bool,
    /// Standard deviation of Gaussian noise on the teacher-forced y_prev (normalised unit).
    #[arg(long, default_value_t = 0.0)]
    pub feedback_noise: f32,
    /// Standard deviation of Gaussian noise on the normalised inputs (z units).
    #[arg(long, default_value_t = 0.0)]
    pub input_noise: f32,
    /// A map of each raw distance reading before the normalisation (OA modules only).
    #[arg(long, value_enum, default_value_t = InputMapArg::Linear)]
    pub input_map: InputMapArg,
}

/// `--input-map`: how an OA module's raw distance readings are mapped before eq. (5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum InputMapArg {
    /// None: the raw readings, as in the paper.
    #[default]
    Linear,
    /// The readings blended half and half with a logistic step at the follow gate of the wall
    /// follower for `--sensors` (raw 205, ≈ 19 cm, for the paper's single rays; 190 for a forward
    /// strip).
    FollowGate,
}

impl InputMapArg {
    /// The core's map, for a wall follower with `teacher`'s parameters.
    pub fn map(self, teacher: &WallFollowerParams) -> InputMap {
        match self {
            Self::Linear => InputMap::Linear,
            Self::FollowGate => InputMap::follow_gate_of(teacher),
        }
    }
}

impl FitArgs {
    /// The fit for `sensors` (an input map at the follow gate is that of their wall follower).
    fn options(&self, seed: u64, sensors: SensorModel) -> TrainOptions {
        TrainOptions {
            washout: self.washout,
            validation_fraction: self.validation,
            ridges: self.ridges.clone().unwrap_or_else(|| log_grid(1e-8, 1.0, 9)),
            direct_inputs: !self.no_direct_inputs,
            feedback_noise: self.feedback_noise,
            input_noise: self.input_noise,
            noise_seed: seed,
            input_map: self.input_map.map(&sensors.wall_follower()),
            ..TrainOptions::default()
        }
    }
}

/// `modrc train oa|gs`.
#[derive(Debug, Args)]
pub struct ModuleArgs {
    /// The demonstration dataset (CSV from `modrc record`).
    #[arg(long, short)]
    pub data: PathBuf,
    /// Output blob (default: oa.blob / gs.blob).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Reservoir.
    #[command(flatten)]
    pub reservoir: ReservoirArgs,
    /// Readout fit.
    #[command(flatten)]
    pub fit: FitArgs,
    /// DAgger.
    #[command(flatten)]
    pub dagger: DaggerArgs,
    /// The distance sensors that recorded `--data`, also those of the DAgger runs (default: those
    /// the dataset names, else single-ray); the blob records them unless single-ray.
    #[arg(long, value_enum)]
    pub sensors: Option<SensorModel>,
}

/// DAgger rounds after the first fit (`train oa`, and `train scm --construction demonstrated`;
/// `modrc_tools::dagger`). The other DAgger flags need `--dagger N`.
#[derive(Debug, Args, Clone)]
pub struct DaggerArgs {
    /// Rounds of: the module drives, the teacher labels what it meets, retrain (0 = none).
    #[arg(long, default_value_t = 0)]
    pub dagger: usize,
    /// The teacher that labels the module's runs; must be the one that recorded `--data` (for
    /// `train scm`, the OA teacher under the switch teacher of `record scm --teacher`).
    #[arg(long, value_enum)]
    pub teacher: Option<OaTeacher>,
    /// Arena of the module's runs (default: the training arena, oa-train or scm-train).
    #[arg(long, requires = "dagger")]
    pub dagger_arena: Option<String>,
    /// Control steps per round (default: as many as the dataset has).
    #[arg(long, requires = "dagger")]
    pub dagger_steps: Option<usize>,
    /// Probability that a step executes the teacher's command instead of the module's (β).
    #[arg(long, default_value_t = TEACHER_SHARE, requires = "dagger")]
    pub dagger_share: f64,
}

/// `modrc train scm`.
#[derive(Debug, Args)]
pub struct ScmArgs {
    /// The OA demonstration dataset (fig7 and red-gated constructions).
    #[arg(long)]
    pub oa_data: Option<PathBuf>,
    /// The GS demonstration dataset (fig7 and red-gated constructions).
    #[arg(long)]
    pub gs_data: Option<PathBuf>,
    /// The switch demonstration from `record scm` (demonstrated construction).
    #[arg(long)]
    pub demo: Option<PathBuf>,
    /// The absent module's two speed inputs: a number (default and paper: 1) or `module` (its own
    /// outputs); fig7 and red-gated constructions.
    #[arg(long)]
    pub fill: Option<Fill>,
    /// Where the present module's speed inputs come from.
    #[arg(long, value_enum, default_value_t = SpeedSource::Teachers)]
    pub speed_source: SpeedSource,
    /// How the two datasets become the S&CM's training sequences.
    #[arg(long, value_enum, default_value_t = Construction::Fig7)]
    pub construction: Construction,
    /// Trained OA blob (with --speed-source modules).
    #[arg(long)]
    pub oa_blob: Option<PathBuf>,
    /// Trained GS blob (with --speed-source modules).
    #[arg(long)]
    pub gs_blob: Option<PathBuf>,
    /// Output blob (default: scm.blob).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Reservoir.
    #[command(flatten)]
    pub reservoir: ReservoirArgs,
    /// Readout fit.
    #[command(flatten)]
    pub fit: FitArgs,

    /// DAgger for the demonstrated construction: the hierarchy drives, the switch teacher labels.
    #[command(flatten)]
    pub dagger: DaggerArgs,
    /// The distance sensors of the demonstrations and the DAgger runs (default: those the first
    /// layer's blobs or the datasets record, else single-ray); the blob records them unless
    /// single-ray.
    #[arg(long, value_enum)]
    pub sensors: Option<SensorModel>,

    /// With `--dagger`: the switch teacher's search and escape turns, as given to `record scm`.
    #[command(flatten)]
    pub switch: SwitchArgs,
}

/// `modrc predict`.
#[derive(Debug, Args)]
pub struct PredictArgs {
    /// The trained module's blob.
    #[arg(long, short)]
    pub blob: PathBuf,
    /// The dataset to run over.
    #[arg(long, short)]
    pub data: PathBuf,
    /// Output CSV.
    #[arg(long, short)]
    pub out: PathBuf,
    /// Feed the module its own previous output instead of the teacher's (closed-loop readout).
    #[arg(long)]
    pub free_run: bool,
    /// OA blob of the first layer (S&CM blobs only).
    #[arg(long)]
    pub oa_blob: Option<PathBuf>,
    /// GS blob of the first layer (S&CM blobs only).
    #[arg(long)]
    pub gs_blob: Option<PathBuf>,
}

/// `modrc export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The trained module's blob.
    pub blob: PathBuf,
    /// Output .npz (default: the blob's name with .npz).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
}

/// `modrc inspect`.
#[derive(Debug, Args)]
pub struct InspectArgs {
    /// The blob to inspect.
    pub blob: PathBuf,
}

/// `modrc arena`.
#[derive(Debug, Args)]
pub struct ArenaArgs {
    /// A built-in arena or a seeded random room (`room-<seed>`); without it, the names are listed.
    pub name: Option<String>,
    /// Write the source to this file instead of standard output.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
}

/// The TOML source of a built-in arena or of a seeded random room, checked to load.
fn arena_source(name: &str) -> Result<String, ToolError> {
    if let Some(src) = modrc_sim::builtin::source(name) {
        return Ok(src.to_string());
    }
    let seed = modrc_sim::rooms::seed_of(name).ok_or_else(|| ToolError::UnknownArena {
        name: name.to_owned(),
        known: modrc_sim::builtin::names().collect::<Vec<_>>().join(", "),
    })?;
    crate::record::room(seed)?;
    Ok(modrc_sim::rooms::room_toml(seed))
}

fn arena_command(args: &ArenaArgs, progress: &Progress) -> Result<(), ToolError> {
    let Some(name) = &args.name else {
        for name in modrc_sim::builtin::names() {
            println!("{name}");
        }
        println!("room-<seed>  (a seeded random room, e.g. room-7)");
        return Ok(());
    };
    let src = arena_source(name)?;
    match &args.out {
        Some(path) => {
            write_bytes(path, src.as_bytes())?;
            progress.note(&format!("wrote {}", path.display()));
        }
        None => print!("{src}"),
    }
    Ok(())
}

/// Loads and validates a blob; `expected` rejects another module with a specific error.
pub fn load_blob(path: &Path, expected: Option<ModuleKind>) -> Result<DynEsn, ToolError> {
    let bytes = read_bytes(path)?;
    let esn = DynEsn::from_blob(&bytes).map_err(|source| ToolError::Blob { path: path.to_owned(), source })?;
    match expected {
        Some(kind) if esn.kind() != kind => {
            Err(ToolError::WrongModule { path: path.to_owned(), expected: kind, found: esn.kind() })
        }
        _ => Ok(esn),
    }
}

/// Prints a training report unless quiet.
fn summarise(kind: ModuleKind, report: &TrainReport, out: &Path, progress: &Progress) {
    if progress.is_quiet() {
        return;
    }
    println!("{kind}: ρ(W_raw) = {:.4}, scale = {:.6}", report.raw_spectral_radius, report.scale);
    println!("  ridge candidates (per sample): teacher-forced / free-run validation NRMSE");
    for c in &report.candidates {
        let mark = if c.ridge == report.ridge { "  <- chosen" } else { "" };
        println!("    λ = {:9.2e}: {:8.4} / {:8.4}{mark}", c.ridge, c.nrmse_validation, c.nrmse_free_run);
    }
    println!(
        "  NRMSE: train {:.4}, validation {:.4}, free-run {:.4} ({} training rows, {} held out)",
        report.nrmse_train,
        report.nrmse_validation,
        report.nrmse_free_run,
        report.samples_train,
        report.samples_validation
    );
    for b in &report.baselines {
        println!("  linear fit on {} alone: validation NRMSE {:.4}", b.name, b.nrmse_validation);
    }
    let times: Vec<String> = report.timings.iter().map(|(name, s)| format!("{name} {s:.2} s")).collect();
    println!("  time: {}", times.join(", "));
    println!("  wrote {}", out.display());
}

fn default_path(given: &Option<PathBuf>, name: &str) -> PathBuf {
    given.clone().unwrap_or_else(|| PathBuf::from(name))
}

/// Runs the command line.
pub fn run(cli: &Cli) -> Result<(), ToolError> {
    let progress = Progress::new(cli.quiet);
    match &cli.command {
        Command::Record(args) => record(args, &progress),
        Command::Train(TrainCommand::Oa(args)) => train_single(ModuleKind::ObstacleAvoidance, args, &progress),
        Command::Train(TrainCommand::Gs(args)) => train_single(ModuleKind::GoalSeeking, args, &progress),
        Command::Train(TrainCommand::Scm(args)) => train_switch(args, &progress),
        Command::Predict(args) => predict_command(args, &progress),
        Command::Export(args) => {
            let esn = load_blob(&args.blob, None)?;
            let out = args.out.clone().unwrap_or_else(|| args.blob.with_extension("npz"));
            crate::export::export_npz(&esn, &out)?;
            progress.note(&format!("wrote {}", out.display()));
            Ok(())
        }
        Command::Run(args) => crate::experiments::commands::run_command(args, &progress),
        Command::Reproduce(args) => crate::experiments::commands::reproduce_command(args, &progress),
        Command::Arena(args) => arena_command(args, &progress),
        Command::Inspect(args) => {
            let bytes = read_bytes(&args.blob)?;
            let text = crate::inspect::describe(&bytes)
                .map_err(|source| ToolError::Blob { path: args.blob.clone(), source })?;
            print!("{text}");
            Ok(())
        }
    }
}

fn record(args: &RecordArgs, progress: &Progress) -> Result<(), ToolError> {
    let default_arena = match args.behaviour {
        Behaviour::Oa => "oa-train",
        Behaviour::Gs => "gs-train",
        Behaviour::Scm => "scm-train",
    };
    let arena = args.arena.as_deref().unwrap_or(default_arena);
    if args.teacher.is_some() && args.behaviour == Behaviour::Gs {
        return Err(ToolError::Options(
            "--teacher chooses the OA teacher (of `record oa` and `record scm`); `record gs` has only the red seeker"
                .into(),
        ));
    }
    if args.switch.given() && args.behaviour != Behaviour::Scm {
        return Err(ToolError::Options(format!("{} set the switch teacher of `record scm`", SwitchArgs::FLAGS)));
    }
    let switch = args.switch.params()?;
    let options = RecordOptions {
        oa_teacher: args.teacher.unwrap_or_default(),
        switch,
        action_noise: ActionNoise { std_steps_s: args.action_noise, correlation_s: args.action_noise_time },
        sim: args.sensors.sim(),
    };
    let data = crate::record::record_with(args.behaviour.module(), arena, args.steps, args.seed, &options, progress)?;
    let out = default_path(&args.out, &format!("{}.csv", args.behaviour.module()));
    data.write_csv(&out)?;
    if !progress.is_quiet() {
        let events = data.samples.iter().filter(|s| !s.event.is_empty()).count();
        println!(
            "recorded {} steps in {arena} (seed {}), {events} with events; wrote {}",
            data.len(),
            args.seed,
            out.display()
        );
    }
    Ok(())
}

/// The switch teacher's search and escape turns (`record scm`, `train scm --dagger`,
/// `run --controller teacher-switch`).
#[derive(Debug, Clone, Copy, Default, Args)]
pub struct SwitchArgs {
    /// Where the switch teacher mixes in goal seeking's search turn while no red is in view
    /// (default: constant).
    #[arg(long, value_enum)]
    pub search: Option<SearchTurn>,
    /// Share (0..1) of that search turn (along a wall, with `--search wall-gated`); default 0.1,
    /// 0.2 with `--search wall-gated`.
    #[arg(long)]
    pub search_share: Option<f32>,
    /// The clockwise turn where seeking and avoiding cancel to a standstill, steps/s (half the
    /// wheel-speed difference, 0..300; default 250; 0 = none, the teacher of the older tables in
    /// `docs/oa-teacher.md`).
    #[arg(long)]
    pub escape_turn: Option<f32>,
}

impl SwitchArgs {
    /// The flags, for messages.
    pub const FLAGS: &'static str = "--search, --search-share and --escape-turn";

    /// Whether any flag was given.
    pub fn given(&self) -> bool {
        self.search.is_some() || self.search_share.is_some() || self.escape_turn.is_some()
    }

    /// The switch teacher's parameters; the share must lie in 0..1, the escape turn in 0..300.
    pub fn params(&self) -> Result<RedSwitchParams, ToolError> {
        let base = self.search.unwrap_or_default().switch();
        let share = self.search_share.unwrap_or(base.search_share);
        if !(0.0..=1.0).contains(&share) {
            return Err(ToolError::Options(format!("--search-share must lie in 0..1, not {share}")));
        }
        let escape_turn = self.escape_turn.unwrap_or(base.escape_turn);
        if !(0.0..=MAX_WHEEL_SPEED).contains(&escape_turn) {
            return Err(ToolError::Options(format!(
                "--escape-turn must lie in 0..{MAX_WHEEL_SPEED} steps/s, not {escape_turn}"
            )));
        }
        Ok(RedSwitchParams { search_share: share, escape_turn, ..base })
    }
}

fn train_single(kind: ModuleKind, args: &ModuleArgs, progress: &Progress) -> Result<(), ToolError> {
    // The DAgger flags are checked before any file is read.
    let teacher = match (args.dagger.dagger, args.dagger.teacher) {
        (0, None) => None,
        (0, Some(_)) => {
            return Err(ToolError::Options(
                "--teacher goes with --dagger N (the teacher labels the DAgger rounds)".into(),
            ))
        }
        _ if kind != ModuleKind::ObstacleAvoidance => {
            return Err(ToolError::Options("--dagger is for `train oa`: the GS teacher remembers where red was".into()))
        }
        (_, None) => {
            return Err(ToolError::Options("--dagger needs --teacher, the teacher that recorded --data".into()))
        }
        (_, Some(teacher)) => Some(teacher),
    };
    let data = Dataset::read_csv(&args.data)?;
    let sensors = SensorModel::for_inputs(args.sensors, &[], &[(&args.data, &data)])?;
    let options = args.fit.options(args.reservoir.seed, sensors);
    let trained = if let Some(teacher) = teacher {
        let dagger = DaggerOptions {
            iterations: args.dagger.dagger,
            steps: args.dagger.dagger_steps.unwrap_or(data.len()),
            arena: args.dagger.dagger_arena.clone().unwrap_or_else(|| "oa-train".into()),
            teacher,
            switch: RedSwitchParams::DEFAULT,
            teacher_share: args.dagger.dagger_share,
            sim: sensors.sim(),
            seed: args.reservoir.seed,
        };
        train_with_dagger(&data, &args.reservoir.overrides(), &options, &dagger, progress)?.0
    } else {
        train_module(kind, &data, &args.reservoir.overrides(), &options, progress)?
    };
    let out = default_path(&args.out, &format!("{kind}.blob"));
    // A module trained on other sensors than the paper's records them.
    write_bytes(&out, &sensors.recorded_in(trained.esn).to_blob())?;
    summarise(kind, &trained.report, &out, progress);
    Ok(())
}

fn train_switch(args: &ScmArgs, progress: &Progress) -> Result<(), ToolError> {
    // Every flag is checked against the construction before any file is read.
    let fill = args.fill.unwrap_or(Fill::Constant(1.0));
    let demonstrated = args.construction == Construction::Demonstrated;
    if demonstrated {
        if args.oa_data.is_some() || args.gs_data.is_some() || args.fill.is_some() {
            return Err(ToolError::Options(
                "--construction demonstrated trains on --demo alone; --oa-data, --gs-data and --fill belong to \
                 fig7 and red-gated"
                    .into(),
            ));
        }
        if args.speed_source != SpeedSource::Modules {
            return Err(ToolError::Options(
                "--construction demonstrated takes its speed inputs from the first layer: add --speed-source modules"
                    .into(),
            ));
        }
    } else if args.demo.is_some() {
        return Err(ToolError::Options("--demo is the switch demonstration of --construction demonstrated".into()));
    }
    let dagger_teacher = match (args.dagger.dagger, args.dagger.teacher) {
        (0, None) if !args.switch.given() => None,
        (0, _) => {
            return Err(ToolError::Options(format!(
                "--teacher, {} go with --dagger N (the switch teacher labels the DAgger rounds)",
                SwitchArgs::FLAGS
            )))
        }
        _ if !demonstrated => {
            return Err(ToolError::Options(
                "--dagger is for --construction demonstrated: the switch teacher labels the hierarchy's runs".into(),
            ))
        }
        (_, None) => {
            return Err(ToolError::Options(
                "--dagger needs --teacher, the OA teacher under the switch teacher that recorded --demo".into(),
            ))
        }
        (_, Some(teacher)) => Some(teacher),
    };
    let switch = args.switch.params()?;
    let uses_modules = args.speed_source == SpeedSource::Modules || fill == Fill::Module;
    if !uses_modules && (args.oa_blob.is_some() || args.gs_blob.is_some()) {
        return Err(ToolError::Options(
            "--oa-blob/--gs-blob are only used with --speed-source modules or --fill module".into(),
        ));
    }
    if fill == Fill::Module && args.speed_source != SpeedSource::Modules {
        return Err(ToolError::Options("--fill module needs --speed-source modules".into()));
    }
    if uses_modules && (args.oa_blob.is_none() || args.gs_blob.is_none()) {
        return Err(ToolError::Options("--speed-source modules needs --oa-blob and --gs-blob".into()));
    }
    let required = |path: &Option<PathBuf>, flag: &str| {
        path.clone()
            .ok_or_else(|| ToolError::Options(format!("--construction {} needs {flag}", args.construction.name())))
    };
    // The demonstrated construction reads one dataset (the switch demonstration), the others two.
    let paths = if demonstrated {
        vec![required(&args.demo, "--demo")?]
    } else {
        vec![required(&args.oa_data, "--oa-data")?, required(&args.gs_data, "--gs-data")?]
    };
    let read = paths.iter().map(|p| Dataset::read_csv(p)).collect::<Result<Vec<_>, _>>()?;
    let data = if demonstrated { ScmData::Switch(&read) } else { ScmData::Primitives { oa: &read[0], gs: &read[1] } };
    let datasets: Vec<(&Path, &Dataset)> = paths.iter().map(PathBuf::as_path).zip(&read).collect();
    // Both blobs are given exactly when `uses_modules` (checked above).
    let modules = match (&args.oa_blob, &args.gs_blob) {
        (Some(oa_path), Some(gs_path)) => Some((
            load_blob(oa_path, Some(ModuleKind::ObstacleAvoidance))?,
            load_blob(gs_path, Some(ModuleKind::GoalSeeking))?,
        )),
        _ => None,
    };
    // The first layer's and the datasets' sensors carry over to the S&CM (and to its DAgger runs).
    let blobs = match (&modules, &args.oa_blob, &args.gs_blob) {
        (Some((oa, gs)), Some(oa_path), Some(gs_path)) => vec![(oa_path.as_path(), oa), (gs_path.as_path(), gs)],
        _ => Vec::new(),
    };
    let sensors = SensorModel::for_inputs(args.sensors, &blobs, &datasets)?;
    let layer = modules.as_ref().map(|(oa, gs)| FirstLayer { oa, gs });
    let scm = ScmOptions { fill, speed_source: args.speed_source, construction: args.construction };
    let options = args.fit.options(args.reservoir.seed, sensors);
    let trained = match (dagger_teacher, layer, data) {
        (Some(teacher), Some(layer), ScmData::Switch([demo])) => {
            let dagger = DaggerOptions {
                iterations: args.dagger.dagger,
                steps: args.dagger.dagger_steps.unwrap_or(demo.len()),
                arena: args.dagger.dagger_arena.clone().unwrap_or_else(|| "scm-train".into()),
                teacher,
                switch,
                teacher_share: args.dagger.dagger_share,
                sim: sensors.sim(),
                seed: args.reservoir.seed,
            };
            let overrides = args.reservoir.overrides();
            train_scm_with_dagger(demo, &overrides, &options, &scm, layer, &dagger, progress)?.0
        }
        _ => train_scm(data, &args.reservoir.overrides(), &options, &scm, layer, progress)?,
    };
    let out = default_path(&args.out, "scm.blob");
    write_bytes(&out, &sensors.recorded_in(trained.trained.esn).to_blob())?;
    summarise(ModuleKind::SwitchCombination, &trained.trained.report, &out, progress);
    if let Some(warning) = &trained.degenerate {
        eprintln!("warning: {warning}");
    }
    Ok(())
}

fn predict_command(args: &PredictArgs, progress: &Progress) -> Result<(), ToolError> {
    let esn = load_blob(&args.blob, None)?;
    check_first_layer(esn.kind(), args.oa_blob.is_some(), args.gs_blob.is_some())?;
    let layer = match (&args.oa_blob, &args.gs_blob) {
        (Some(oa), Some(gs)) => Some(FirstLayerModules {
            oa: load_blob(oa, Some(ModuleKind::ObstacleAvoidance))?,
            gs: load_blob(gs, Some(ModuleKind::GoalSeeking))?,
        }),
        _ => None,
    };
    let data = Dataset::read_csv(&args.data)?;
    // A module predicts only on readings of the sensors it was trained with.
    SensorModel::for_inputs(None, &[(&args.blob, &esn)], &[(&args.data, &data)])?;
    let washout = esn.training().washout as usize;
    if data.len() <= washout {
        return Err(ToolError::DatasetContent {
            what: args.data.display().to_string(),
            message: format!(
                "{} rows leave none after the blob's washout of {washout} rows: nothing to predict",
                data.len()
            ),
        });
    }
    let feedback = if args.free_run { Feedback::FreeRun } else { Feedback::TeacherForced };
    let p = predict(&esn, layer.as_ref(), &data, feedback)?;
    write_prediction(&args.out, &data, &p)?;
    if !progress.is_quiet() {
        // Split where training did: the held-out tail is the blob's validation fraction.
        let split = split_point(data.len(), validation_fraction(&esn)).max(washout);
        // An empty part (a dataset too short for a held-out tail) has no figure.
        let figure = |rows: std::ops::Range<usize>| {
            if rows.is_empty() {
                "— (no rows)".to_string()
            } else {
                format!("{:.4}", p.nrmse(rows, washout..data.len()))
            }
        };
        println!(
            "{} over {} rows ({}): NRMSE after the washout {}; rows {washout}..{split} {}, {split}.. {}",
            esn.kind(),
            data.len(),
            if args.free_run { "free-run" } else { "teacher-forced" },
            figure(washout..data.len()),
            figure(washout..split),
            figure(split..data.len()),
        );
        println!("wrote {}", args.out.display());
    }
    Ok(())
}
