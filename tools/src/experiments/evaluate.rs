//! Repeated closed-loop runs of one agent in one arena over seeds, in parallel, summarised.
//!
//! Seed `s` perturbs the start pose and the sensor noise ([`Perturbation`]) and seeds the
//! simulator; the agent is cloned and reset for every run, so runs are independent and the
//! summary is a pure function of (agent, arena, seeds).

use indicatif::ProgressBar;
use modrc_sim::{Arena, SimConfig};
use serde::Serialize;

use super::closed_loop::{perturbed_start, run_episode, Agent, Episode, Perturbation, Stop};
use super::metrics::RunMetrics;
use super::parallel::map_ordered;
use super::red_period::{red_period, spread_starts, with_red_period_at};
use super::stats::{PairedTimes, SuccessRate, Summary};
use crate::error::ToolError;
use crate::progress::Progress;

/// What every run of a sweep shares: the simulator, and how a run's seed perturbs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditions {
    /// The simulator (its sensor noise is replaced by the perturbation's).
    pub sim: SimConfig,
    /// How seed `s` moves the start and which sensor noise it adds.
    pub perturbation: Perturbation,
}

impl Conditions {
    /// `perturbation` in the default simulator.
    pub fn new(perturbation: Perturbation) -> Self {
        Self { sim: SimConfig::default(), perturbation }
    }
}

/// Runs `agent` once with `seed`'s perturbation, in the default simulator ([`SimConfig::default`]).
pub fn run_seeded(
    arena: &Arena,
    agent: &Agent,
    seed: u64,
    perturbation: &Perturbation,
    stop: Stop,
) -> Result<Episode, ToolError> {
    run_seeded_with(&Conditions::new(*perturbation), arena, agent, seed, stop)
}

/// Runs `agent` once under `conditions` with `seed`'s perturbation.
pub fn run_seeded_with(
    conditions: &Conditions,
    arena: &Arena,
    agent: &Agent,
    seed: u64,
    stop: Stop,
) -> Result<Episode, ToolError> {
    let arena = perturbed_start(arena, seed, &conditions.perturbation);
    let mut config = conditions.sim;
    config.sensors.noise_std = conditions.perturbation.sensor_noise;
    let mut agent = agent.clone();
    run_episode(&arena, config, seed, &mut agent, stop)
}

/// Runs `agent` for every seed in `seeds` under `conditions`, on both cores; metrics in seed order.
pub fn sweep(
    conditions: &Conditions,
    arena: &Arena,
    agent: &Agent,
    seeds: &[u64],
    stop: Stop,
    progress: &Progress,
    label: &str,
) -> Result<Vec<RunMetrics>, ToolError> {
    let name = agent.name();
    let bar = progress.bar(seeds.len() as u64, label);
    sweep_map(conditions, arena, agent, seeds, stop, &bar, |e| RunMetrics::of(e, name))
}

/// Runs `agent` for every seed under `conditions` and maps each episode with `measure`, on both
/// cores, in seed order, advancing `bar` once per run.
pub fn sweep_map<T, F>(
    conditions: &Conditions,
    arena: &Arena,
    agent: &Agent,
    seeds: &[u64],
    stop: Stop,
    bar: &ProgressBar,
    measure: F,
) -> Result<Vec<T>, ToolError>
where
    T: Send,
    F: Fn(&Episode) -> T + Sync + Send,
{
    map_ordered(seeds, bar, |&seed| run_seeded_with(conditions, arena, agent, seed, stop).map(|e| measure(&e)))
        .into_iter()
        .collect()
}

/// Runs `agent` once per seed of `seeds` in the red-period arena `red`, in parallel: the `k`-th
/// run with its red period starting at [`spread_starts`]`(seeds.len())[k]` and `steps` (a run
/// of the paper's period) moved as far. `measure` gets each episode and its red period; results
/// in seed order. Fails if `red` has no red period.
pub fn sweep_red_period_starts<T, F>(
    conditions: &Conditions,
    red: &Arena,
    agent: &Agent,
    seeds: &[u64],
    steps: usize,
    bar: &ProgressBar,
    measure: F,
) -> Result<Vec<T>, ToolError>
where
    T: Send,
    F: Fn(&Episode, (u64, u64)) -> T + Sync + Send,
{
    let no_period = || ToolError::Options(format!("arena `{}` has no red object to start a red period", red.name));
    let (paper_start, _) = red_period(red).ok_or_else(no_period)?;
    let runs: Vec<(u64, u64)> = seeds.iter().copied().zip(spread_starts(seeds.len())).collect();
    map_ordered(&runs, bar, |&(seed, start)| {
        let moved = with_red_period_at(red, start).ok_or_else(no_period)?;
        let period = red_period(&moved).ok_or_else(no_period)?;
        let steps = (start + steps as u64).saturating_sub(paper_start) as usize;
        run_seeded_with(conditions, &moved, agent, seed, Stop::steps(steps)).map(|e| measure(&e, period))
    })
    .into_iter()
    .collect()
}

/// Runs `agent` once in each seeded random room `room-<seed>` of `rooms` ([`modrc_sim::rooms`])
/// in the simulator `sim`, on both cores; metrics in room order.
///
/// The room is the variation, so the start pose is the room's own; the run's seed (the room's)
/// draws the distance sensors' noise σ = `sensor_noise` and seeds the simulator.
pub fn sweep_rooms(
    sim: &SimConfig,
    rooms: &[u64],
    agent: &Agent,
    sensor_noise: f64,
    stop: Stop,
    progress: &Progress,
    label: &str,
) -> Result<Vec<RunMetrics>, ToolError> {
    let noise_only = Conditions { sim: *sim, perturbation: Perturbation { sensor_noise, ..Perturbation::NONE } };
    let bar = progress.bar(rooms.len() as u64, label);
    map_ordered(rooms, &bar, |&seed| {
        run_seeded_with(&noise_only, &crate::record::room(seed)?, agent, seed, stop)
            .map(|e| RunMetrics::of(&e, agent.name()))
    })
    .into_iter()
    .collect()
}

/// Time and distance to the first catch over seeds (Table I), with the success rate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReachSummary {
    /// Runs that caught the target within the step limit.
    pub success: SuccessRate,
    /// Time to the target over successful runs, seconds.
    pub time_s: Summary,
    /// Distance to the target over successful runs, metres.
    pub distance_m: Summary,
    /// Collisions over all runs.
    pub collisions: Summary,
    /// Runs with a stall.
    pub stalled_runs: usize,
    /// Step limit of a run, seconds.
    pub limit_s: f64,
}

impl ReachSummary {
    /// Summarises runs that stopped by `stop` (at the first catch or at its step limit).
    pub fn of(runs: &[RunMetrics], stop: Stop) -> Self {
        Self {
            success: SuccessRate::of(runs.iter().map(|r| r.catches > 0)),
            time_s: Summary::of(runs.iter().filter_map(|r| r.time_to_first_catch_s)),
            distance_m: Summary::of(runs.iter().filter_map(|r| r.distance_to_first_catch_m)),
            collisions: Summary::of(runs.iter().map(|r| r.collisions as f64)),
            stalled_runs: runs.iter().filter(|r| r.stalled).count(),
            limit_s: stop.limit_s(),
        }
    }
}

#[cfg(test)]
impl ReachSummary {
    /// For tests: `successes` of 20 runs, each reaching the object in `time_s` over `time_s / 30`
    /// metres, none colliding, `stalled_runs` of them with a stall, a limit of 640 s.
    pub(crate) fn uniform(successes: usize, time_s: f64, stalled_runs: usize) -> Self {
        let times = vec![time_s; successes];
        Self {
            success: SuccessRate { successes, trials: 20 },
            time_s: Summary::of(times.iter().copied()),
            distance_m: Summary::of(times.iter().map(|t| t / 30.0)),
            collisions: Summary::of([0.0; 20]),
            stalled_runs,
            limit_s: 640.0,
        }
    }
}

/// `a`'s and `b`'s times to the first catch compared seed by seed ([`PairedTimes`]); both must
/// have run the same seeds in the same order, as [`sweep`] returns them.
pub fn paired_times(a: &[RunMetrics], b: &[RunMetrics]) -> Result<PairedTimes, ToolError> {
    let same_seeds = a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.seed == y.seed);
    if !same_seeds {
        return Err(ToolError::Simulation(format!(
            "cannot pair runs seed by seed: {} runs of {} against {} of {} on other seeds",
            a.len(),
            a.first().map_or("nothing", |r| r.controller.as_str()),
            b.len(),
            b.first().map_or("nothing", |r| r.controller.as_str())
        )));
    }
    Ok(PairedTimes::of(a.iter().zip(b).map(|(x, y)| (x.time_to_first_catch_s, y.time_to_first_catch_s))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::closed_loop::vector_teachers;
    use crate::record::{OaTeacher, SensorModel};

    #[test]
    fn runs_pair_only_on_the_same_seeds_in_the_same_order() {
        let arena = modrc_sim::builtin::arena("scenario1").expect("a built-in arena");
        let agent = vector_teachers(OaTeacher::default(), SensorModel::SingleRay);
        let runs = |seeds: &[u64]| {
            let unperturbed = Conditions::new(Perturbation::NONE);
            sweep(&unperturbed, &arena, &agent, seeds, Stop::steps(5), &Progress::hidden(), "pairing")
                .expect("five steps run")
        };
        let (a, other) = (runs(&[0, 1]), runs(&[0, 2]));
        let paired = paired_times(&a, &a).expect("the same seeds pair");
        assert_eq!((paired.seeds, paired.a_faster, paired.b_faster), (2, 0, 0), "no run reaches the object in 5 steps");
        assert!(paired_times(&a, &other).is_err(), "seed 1 against seed 2");
        assert!(paired_times(&a, &a[..1]).is_err(), "two runs against one");
        assert!(paired_times(&a, &[a[1].clone(), a[0].clone()]).is_err(), "another order");
    }
}
