//! Fig. 8/9's experiment measured: the hierarchy before, during and after the red period.
//!
//! The `hierarchy` arena puts the red object in at `appear_step`, moves it on each catch and
//! removes it at `disappear_step`. A working hierarchy keeps moving before the red period (no
//! stall, not spinning in place), drives to the object during it (catches, GS-like output), and
//! returns to moving about after it. [`PhaseMetrics`] says how much of that happened.
//!
//! The paper starts the red period after 1164 samples, when a robot going round the room is at
//! one point of its loop; whether the object comes into view before it is removed depends on
//! that point. [`spread_starts`] and [`with_red_period_at`] move the period to other start
//! times, so the same experiment can be run from every point of the loop ([`RedPeriodStarts`]).

use modrc_sim::metrics::{classify, Motion, MOTION_WINDOW_S};
use modrc_sim::Arena;
use serde::Serialize;

use super::closed_loop::{Behaviour, Episode, CONTROL_STEP_S};

/// Least mean speed, m/s, of a phase that [keeps moving](PhaseMetrics::keeps_moving): about a
/// quarter of the e-puck's 3.9 cm/s at full speed.
pub const KEEPS_MOVING_MIN_SPEED_M_S: f64 = 0.01;

/// One phase of the run (before / during / after the red period).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Phase {
    /// Steps in the phase.
    pub steps: usize,
    /// Distance travelled, metres.
    pub distance_m: f64,
    /// Steps whose 10 s window is a stall.
    pub stalled_steps: usize,
    /// Steps whose 10 s window is a spin.
    pub spinning_steps: usize,
    /// Fraction of steps where the S&CM followed GS (NaN without probes).
    pub gs_fraction: f64,
}

/// The red-period experiment of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhaseMetrics {
    /// Before the object appears.
    pub before: Phase,
    /// While it is in the arena.
    pub during: Phase,
    /// After it is removed.
    pub after: Phase,
    /// Catches during the red period.
    pub catches: usize,
    /// Steps from the object's appearance to the first catch.
    pub steps_to_first_catch: Option<u64>,
    /// Collisions in the whole run.
    pub collisions: usize,
}

/// The red period `[appear, disappear)` of the arena's first target, steps.
pub fn red_period(arena: &Arena) -> Option<(u64, u64)> {
    let r = arena.routes.first()?;
    Some((r.appear_step, r.disappear_step.unwrap_or(u64::MAX)))
}

/// The earliest start of [`spread_starts`], steps (≈ 23 s: the robot has left its start pose).
pub const EARLIEST_START_STEP: u64 = 364;

/// Steps between successive [`spread_starts`] (6.4 s).
pub const START_SPACING_STEPS: u64 = 100;

/// `count` red-period starts, steps: [`EARLIEST_START_STEP`] onwards, [`START_SPACING_STEPS`]
/// apart. Twenty of them span 1900 steps (2 min), about one loop of the `hierarchy` room for a
/// robot following its walls, and include the paper's 1164.
pub fn spread_starts(count: usize) -> Vec<u64> {
    (0..count as u64).map(|k| EARLIEST_START_STEP + k * START_SPACING_STEPS).collect()
}

/// `arena` with its first target's red period moved to begin at `start` (steps), as long as
/// before; `None` if it has no target.
pub fn with_red_period_at(arena: &Arena, start: u64) -> Option<Arena> {
    let mut moved = arena.clone();
    let route = moved.routes.first_mut()?;
    route.disappear_step = route.disappear_step.map(|d| start.saturating_add(d.saturating_sub(route.appear_step)));
    route.appear_step = start;
    let object = moved.objects.get_mut(route.object)?;
    object.present = start == 0;
    Some(moved)
}

/// The red-period experiment started at other times: the `k`-th run (seed `k` of the reported
/// ones) has its red period start at `starts[k]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RedPeriodStarts {
    /// Start of each run's red period, steps.
    pub starts: Vec<u64>,
    /// The default hierarchy.
    pub rc: Vec<PhaseMetrics>,
    /// The switch teacher in the same runs.
    pub switch_teacher: Vec<PhaseMetrics>,
}

impl PhaseMetrics {
    /// Measures an episode in an arena whose first target has a red period.
    pub fn of(episode: &Episode, period: (u64, u64)) -> Self {
        let trace = &episode.trace;
        let window = (MOTION_WINDOW_S / episode.control_step_s).ceil() as usize;
        let motion = classify(trace, window);
        let poses: Vec<_> = trace.poses().collect();
        let phase_of = |range: std::ops::Range<usize>| {
            let range = range.start.min(trace.steps.len())..range.end.min(trace.steps.len());
            let steps = range.len();
            let distance_m = range.clone().map(|k| (poses[k + 1].position - poses[k].position).length()).sum();
            let stalled_steps = range.clone().filter(|&k| motion[k] == Some(Motion::Stalled)).count();
            let spinning_steps = range.clone().filter(|&k| motion[k] == Some(Motion::Spinning)).count();
            let gs = range
                .clone()
                .filter(|&k| episode.probes.get(k).is_some_and(|p| p.behaviour == Behaviour::GoalSeeking))
                .count();
            let gs_fraction = if episode.probes.is_empty() || steps == 0 { f64::NAN } else { gs as f64 / steps as f64 };
            Phase { steps, distance_m, stalled_steps, spinning_steps, gs_fraction }
        };
        let (a, d) = (period.0 as usize, period.1.min(usize::MAX as u64) as usize);
        let caught: Vec<u64> = modrc_sim::metrics::catches(trace).iter().map(|c| c.step).collect();
        let in_period: Vec<u64> = caught.iter().copied().filter(|&s| s >= period.0 && s < period.1).collect();
        Self {
            before: phase_of(0..a),
            during: phase_of(a..d),
            after: phase_of(d..trace.steps.len()),
            catches: in_period.len(),
            steps_to_first_catch: in_period.first().map(|s| s + 1 - period.0),
            collisions: modrc_sim::metrics::collision_count(trace),
        }
    }

    /// Moving before and after the red period: no stall, at most a quarter of the time spinning,
    /// and at least [`KEEPS_MOVING_MIN_SPEED_M_S`] on average.
    pub fn keeps_moving(&self) -> bool {
        [self.before, self.after].iter().all(|p| {
            p.steps == 0
                || (p.stalled_steps == 0
                    && p.spinning_steps * 4 <= p.steps
                    && p.distance_m >= KEEPS_MOVING_MIN_SPEED_M_S * p.steps as f64 * CONTROL_STEP_S)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_starts_cover_a_loop_of_the_room_and_include_the_papers() {
        let s = spread_starts(20);
        assert_eq!(s.len(), 20);
        assert_eq!(s[0], EARLIEST_START_STEP);
        assert!(s.windows(2).all(|w| w[1] - w[0] == START_SPACING_STEPS));
        assert!(s[19] - s[0] >= 1800, "{s:?}");
        let paper = red_period(&modrc_sim::builtin::arena("hierarchy").unwrap()).unwrap().0;
        assert!(s.contains(&paper), "{paper} not in {s:?}");
    }

    #[test]
    fn a_moved_red_period_keeps_its_length_and_nothing_else_changes() {
        let paper = modrc_sim::builtin::arena("hierarchy").unwrap();
        let (a, d) = red_period(&paper).unwrap();
        let moved = with_red_period_at(&paper, 364).unwrap();
        assert_eq!(red_period(&moved), Some((364, 364 + d - a)));
        let target = moved.routes[0].object;
        assert!(!moved.objects[target].present);
        let mut back = moved.clone();
        back.routes[0].appear_step = a;
        back.routes[0].disappear_step = Some(d);
        assert_eq!(back, paper);
        assert!(with_red_period_at(&paper, 0).unwrap().objects[target].present);
        assert_eq!(with_red_period_at(&modrc_sim::builtin::arena("oa-test").unwrap(), 364), None);
    }
}
