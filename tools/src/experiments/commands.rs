//! The `modrc run` and `modrc reproduce` subcommands: their arguments and what they do.

use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;
use clap::{Args, ValueEnum};
use modrc_core::ModuleKind;

use super::ablation::Ablation;
use super::closed_loop::{teacher_gs, teacher_oa, teacher_switch, vector_teachers, Perturbation, Stop};
use super::evaluate::{run_seeded_with, Conditions};
use super::figures::{arena_scene, behaviour_trajectories, collision_points, fig9_series, trajectory};
use super::metrics::{trace_csv, RunMetrics};
use super::pipeline::{hierarchy_agent, module_agent, vector_modules_agent};
use super::reproduce::{reproduce, ReproduceOptions, SELECTION_SEEDS_FROM};
use crate::cli::{load_blob, SwitchArgs};
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::plot::Shade;
use crate::progress::Progress;
use crate::record::{OaTeacher, SearchTurn, SensorModel};

/// Which controller drives the robot in `modrc run`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ControllerChoice {
    /// The OA teacher (`--teacher`).
    TeacherOa,
    /// The GS teacher (red seeker).
    TeacherGs,
    /// The S&CM's switch teacher (`RedSwitch` over `--teacher` and the red seeker; what `record
    /// scm` records).
    TeacherSwitch,
    /// One learned module (`--blob`).
    Module,
    /// The learned hierarchy (`--oa-blob`, `--gs-blob`, `--scm-blob`).
    Hierarchy,
    /// The vector method over the teachers (the OA one chosen by `--teacher`).
    VectorTeachers,
    /// The vector method over the learned modules (`--oa-blob`, `--gs-blob`).
    VectorModules,
}

/// `modrc run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Built-in arena name, seeded random room (`room-<seed>`, e.g. `room-7`) or TOML arena file.
    #[arg(long, default_value = "oa-test")]
    pub arena: String,
    /// The controller.
    #[arg(long, value_enum, default_value_t = ControllerChoice::TeacherOa)]
    pub controller: ControllerChoice,
    /// The OA teacher of `teacher-oa`, `teacher-switch` and `vector-teachers` (default: braitenberg).
    #[arg(long, value_enum)]
    pub teacher: Option<OaTeacher>,
    /// The search and escape turns of `teacher-switch`.
    #[command(flatten)]
    pub switch: SwitchArgs,
    /// A learned OA or GS module (with `--controller module`).
    #[arg(long)]
    pub blob: Option<PathBuf>,
    /// Learned OA module (hierarchy, vector-modules).
    #[arg(long)]
    pub oa_blob: Option<PathBuf>,
    /// Learned GS module (hierarchy, vector-modules).
    #[arg(long)]
    pub gs_blob: Option<PathBuf>,
    /// Learned S&CM (hierarchy).
    #[arg(long)]
    pub scm_blob: Option<PathBuf>,
    /// Control steps (64 ms each).
    #[arg(long, default_value_t = 4000)]
    pub steps: usize,
    /// Stop after this many catches.
    #[arg(long)]
    pub stop_after_catches: Option<u64>,
    /// Seed of the run (simulator; with --perturb also the start pose and sensor noise).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Vary the start pose (±5 cm, ±0.25 rad) and add sensor noise (σ = 2) by seed, as Table I.
    #[arg(long)]
    pub perturb: bool,
    /// The distance sensors' model (default: the one the blobs record, else single-ray; a blob
    /// that records another is refused).
    #[arg(long, value_enum)]
    pub sensors: Option<SensorModel>,
    /// Output directory for metrics.json (and trace.csv, plot.png/svg on request).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Also write the trace as CSV.
    #[arg(long)]
    pub trace: bool,
    /// Also write a plot of the trajectory.
    #[arg(long)]
    pub plot: bool,
}

/// `modrc reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Small reservoirs and short runs (about half a minute on two cores).
    #[arg(long)]
    pub quick: bool,
    /// Output directory.
    #[arg(long, short, default_value = "reproduce-out")]
    pub out: PathBuf,
    /// Seeds per repeated experiment, 20 to 1000 (the selection runs use seeds from 1000 on).
    #[arg(long, default_value_t = 20, value_parser = RangedU64ValueParser::<usize>::new().range(20..=SELECTION_SEEDS_FROM))]
    pub seeds: usize,
    /// Seed of the demonstrations and reservoirs.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Ablation list (default: full at the paper's sizes, short with --quick)
    #[arg(long, value_enum)]
    pub ablation: Option<Ablation>,
    /// The distance sensors of every recording and run (the paper's: single-ray).
    #[arg(long, value_enum, default_value_t = SensorModel::SingleRay)]
    pub sensors: SensorModel,
    /// The switch teacher's search turn while no red is in view.
    #[arg(long, value_enum, default_value_t = SearchTurn::Constant)]
    pub search: SearchTurn,
}

fn need(path: &Option<PathBuf>, flag: &str, controller: &str) -> Result<PathBuf, ToolError> {
    path.clone().ok_or_else(|| ToolError::Options(format!("--controller {controller} needs {flag}")))
}

/// The `kind` module that `controller` needs from `flag`, and where it was read from.
fn first_layer_blob(
    path: &Option<PathBuf>,
    flag: &str,
    controller: &str,
    kind: ModuleKind,
) -> Result<(PathBuf, DynEsn), ToolError> {
    let path = need(path, flag, controller)?;
    let esn = load_blob(&path, Some(kind))?;
    Ok((path, esn))
}

/// Runs `modrc run`.
pub fn run_command(args: &RunArgs, progress: &Progress) -> Result<(), ToolError> {
    use ControllerChoice::{Hierarchy, Module, VectorModules};
    // A file where the output directory should be is refused before the run, not after it.
    if let Some(out) = &args.out {
        crate::atomic::check_out_dir(out)?;
    }
    let oa_teacher = args.teacher.unwrap_or_default();
    let takes_teacher = matches!(
        args.controller,
        ControllerChoice::TeacherOa | ControllerChoice::TeacherSwitch | ControllerChoice::VectorTeachers
    );
    if args.teacher.is_some() && !takes_teacher {
        return Err(ToolError::Options(
            "--teacher goes with --controller teacher-oa, teacher-switch or vector-teachers".into(),
        ));
    }
    if args.switch.given() && args.controller != ControllerChoice::TeacherSwitch {
        return Err(ToolError::Options(format!("{} go with --controller teacher-switch", SwitchArgs::FLAGS)));
    }
    // A blob flag the controller does not read is refused, not ignored.
    let first_layer = (matches!(args.controller, Hierarchy | VectorModules), "hierarchy or vector-modules");
    for (given, flag, (takes, controllers)) in [
        (args.blob.is_some(), "--blob", (args.controller == Module, "module")),
        (args.oa_blob.is_some(), "--oa-blob", first_layer),
        (args.gs_blob.is_some(), "--gs-blob", first_layer),
        (args.scm_blob.is_some(), "--scm-blob", (args.controller == Hierarchy, "hierarchy")),
    ] {
        if given && !takes {
            return Err(ToolError::Options(format!("{flag} goes with --controller {controllers}")));
        }
    }
    let arena = crate::record::resolve_arena(&args.arena)?;
    let teachers = args.sensors.unwrap_or_default();
    let (agent, sensors) = match args.controller {
        ControllerChoice::TeacherOa => (teacher_oa(oa_teacher, teachers), teachers),
        ControllerChoice::TeacherGs => (teacher_gs(), teachers),
        ControllerChoice::TeacherSwitch => (teacher_switch(oa_teacher, args.switch.params()?, teachers), teachers),
        ControllerChoice::VectorTeachers => (vector_teachers(oa_teacher, teachers), teachers),
        ControllerChoice::Module => {
            let path = need(&args.blob, "--blob", "module")?;
            let esn = load_blob(&path, None)?;
            if esn.kind() == ModuleKind::SwitchCombination {
                return Err(ToolError::Options(
                    "--controller module takes an OA or GS blob; use --controller hierarchy for an S&CM".into(),
                ));
            }
            (module_agent(&esn)?, SensorModel::for_blobs(args.sensors, &[(&path, &esn)])?)
        }
        ControllerChoice::Hierarchy => {
            let blob = |path, flag, kind| first_layer_blob(path, flag, "hierarchy", kind);
            let (oa_path, oa) = blob(&args.oa_blob, "--oa-blob", ModuleKind::ObstacleAvoidance)?;
            let (gs_path, gs) = blob(&args.gs_blob, "--gs-blob", ModuleKind::GoalSeeking)?;
            let (scm_path, scm) = blob(&args.scm_blob, "--scm-blob", ModuleKind::SwitchCombination)?;
            let blobs = [(oa_path.as_path(), &oa), (&gs_path, &gs), (&scm_path, &scm)];
            (hierarchy_agent(&oa, &gs, &scm, args.seed)?, SensorModel::for_blobs(args.sensors, &blobs)?)
        }
        ControllerChoice::VectorModules => {
            let blob = |path, flag, kind| first_layer_blob(path, flag, "vector-modules", kind);
            let (oa_path, oa) = blob(&args.oa_blob, "--oa-blob", ModuleKind::ObstacleAvoidance)?;
            let (gs_path, gs) = blob(&args.gs_blob, "--gs-blob", ModuleKind::GoalSeeking)?;
            let blobs = [(oa_path.as_path(), &oa), (&gs_path, &gs)];
            (vector_modules_agent(&oa, &gs)?, SensorModel::for_blobs(args.sensors, &blobs)?)
        }
    };
    if args.steps == 0 {
        return Err(ToolError::Options("--steps must be at least 1".into()));
    }
    if (args.trace || args.plot) && args.out.is_none() {
        return Err(ToolError::Options("--trace and --plot need --out DIR".into()));
    }
    let perturbation = if args.perturb { super::reproduce::PERTURBATION } else { Perturbation::NONE };
    let stop = Stop { max_steps: args.steps, after_catches: args.stop_after_catches };
    let conditions = Conditions { sim: sensors.sim(), perturbation };
    let episode = run_seeded_with(&conditions, &arena, &agent, args.seed, stop)?;
    let metrics = RunMetrics::of(&episode, agent.name());
    if !progress.is_quiet() {
        println!("{}", metrics.describe());
    }
    if let Some(out) = &args.out {
        crate::atomic::create_out_dir(out)?;
        crate::report::write_json(&out.join("metrics.json"), &metrics)?;
        if args.trace {
            let path = out.join("trace.csv");
            crate::atomic::write_bytes(&path, trace_csv(&episode).as_bytes())?;
        }
        if args.plot {
            let mut scene = arena_scene(&arena, &format!("{} in {} (seed {})", agent.name(), arena.name, args.seed));
            if episode.probes.is_empty() {
                scene.trajectories.push(trajectory(&episode, Shade::Black, agent.name()));
            } else {
                scene.trajectories = behaviour_trajectories(&episode);
                let ts = fig9_series(&episode, "S&CM states and coordinates");
                crate::plot::write_time_series(&ts, &out.join("states"))?;
            }
            scene.crosses = collision_points(&episode);
            crate::plot::write_scene(&scene, &out.join("plot"))?;
        }
        progress.note(&format!("wrote {}", out.display()));
    }
    Ok(())
}

/// Runs `modrc reproduce`.
pub fn reproduce_command(args: &ReproduceArgs, progress: &Progress) -> Result<(), ToolError> {
    let ablation = args.ablation.unwrap_or(if args.quick { Ablation::Short } else { Ablation::Full });
    let options = ReproduceOptions {
        quick: args.quick,
        out: args.out.clone(),
        seeds: args.seeds,
        seed: args.seed,
        ablation,
        sensors: args.sensors,
        search: args.search,
    };
    let results = reproduce(&options, progress)?;
    if !progress.is_quiet() {
        let t = &results.table1;
        println!(
            "Table I (RC / vector): scenario 1 {} / {}, scenario 2 {} / {}",
            t.rc_s1.success.display(),
            t.vector_s1.success.display(),
            t.rc_s2.success.display(),
            t.vector_s2.success.display()
        );
        println!("wrote {} ({:.0} s)", args.out.join("report.md").display(), results.wall_clock_s);
    }
    Ok(())
}
