//! Recording a teacher's demonstration in the simulator (`modrc record`, §IV, Fig. 4).
//!
//! The teacher ([`BraitenbergAvoidance`] for OA, [`RedSeeker`] for GS) drives the robot in its
//! training arena (`oa-train`: a cube moved at random moments; `gs-train`: the red object moved on
//! each catch) or in any built-in or TOML arena; every control step becomes one dataset row: the
//! senses at the start of the step, the speeds the teacher chose, and what the supervisor did.

use std::path::Path;

use modrc_core::teacher::{BraitenbergAvoidance, RedSeeker};
use modrc_core::{Controller, ModuleKind};
use modrc_sim::trace::{EventKind, StepRecord};
use modrc_sim::{builtin, Arena, Simulation};

use crate::dataset::{Dataset, Sample};
use crate::error::ToolError;
use crate::progress::Progress;

/// A built-in arena by name, or an arena TOML file by path.
pub fn resolve_arena(name: &str) -> Result<Arena, ToolError> {
    if let Ok(arena) = builtin::arena(name) {
        return Ok(arena);
    }
    let path = Path::new(name);
    if path.is_file() {
        return Arena::from_file(path).map_err(|e| ToolError::Simulation(format!("{name}: {e}")));
    }
    Err(ToolError::UnknownArena { name: name.to_owned(), known: builtin::names().collect::<Vec<_>>().join(", ") })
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

/// Runs the teacher of `kind` for `steps` control steps in `arena` (a name or a file).
pub fn record(
    kind: ModuleKind,
    arena: &str,
    steps: usize,
    seed: u64,
    progress: &Progress,
) -> Result<Dataset, ToolError> {
    let arena = resolve_arena(arena)?;
    let mut teacher: Box<dyn Controller> = match kind {
        ModuleKind::ObstacleAvoidance => Box::new(BraitenbergAvoidance::default()),
        ModuleKind::GoalSeeking => Box::new(RedSeeker::default()),
        ModuleKind::SwitchCombination => {
            return Err(ToolError::Options("the S&CM has no teacher; record oa and gs".into()));
        }
    };
    let mut sim = Simulation::new(&arena, seed);
    let bar = progress.bar(steps as u64, &format!("recording {kind} in {}", arena.name));
    let mut samples = Vec::with_capacity(steps);
    for k in 0..steps {
        let observation = sim.observe();
        let speeds = teacher
            .control(&observation)
            .map_err(|e| ToolError::Simulation(format!("the {kind} teacher failed at step {k}: {e}")))?;
        samples.push(sample_of(&sim.step(speeds)));
        if k % 500 == 499 {
            bar.inc(500);
        }
    }
    bar.finish_and_clear();
    Ok(Dataset { samples })
}
