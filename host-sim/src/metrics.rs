//! Numbers about a run for `modrc run` and the tests: distance travelled, collisions, catches,
//! and whether the robot got stuck (a *stall*) or turned in place (a *spin*).
//!
//! **Stall and spin.** Over every window of [`MOTION_WINDOW_S`] (10 s = 157 steps) the robot's
//! *translation* is the largest distance of its centre from where it was at the window's start,
//! and its *rotation* the largest deviation of its (unwrapped) heading from the start heading.
//! A window with translation < [`STALL_MAX_TRANSLATION_M`] (1 cm) is a **stall** if its rotation is
//! < [`STALL_MAX_ROTATION_RAD`] (0.1 rad) — neither moving nor turning — and a **spin** otherwise
//! (turning in place without getting anywhere). A step is stalled (spinning) when the window
//! ending at it is.

use crate::geometry::wrap_angle;
use crate::trace::{EventKind, Trace};

/// Length of the stall/spin window, seconds.
pub const MOTION_WINDOW_S: f64 = 10.0;
/// Translation below which a window counts as not moving, metres.
pub const STALL_MAX_TRANSLATION_M: f64 = 0.01;
/// Rotation below which a window that does not move counts as a stall (else a spin), radians.
pub const STALL_MAX_ROTATION_RAD: f64 = 0.1;

/// Path length of the robot's centre, metres.
pub fn distance_travelled(trace: &Trace) -> f64 {
    let poses: Vec<_> = trace.poses().collect();
    poses.windows(2).map(|w| (w[1].position - w[0].position).length()).sum()
}

/// Number of collisions (contacts begun).
pub fn collision_count(trace: &Trace) -> usize {
    trace.collisions().count()
}

/// A catch of a target.
#[derive(Clone, Debug, PartialEq)]
pub struct Catch {
    /// Step during which it happened.
    pub step: u64,
    /// Time at the end of that step, seconds.
    pub time: f64,
    /// The target's name.
    pub target: String,
}

/// All catches, in order.
pub fn catches(trace: &Trace) -> Vec<Catch> {
    trace
        .events()
        .filter_map(|e| match &e.kind {
            EventKind::Catch { target, .. } => Some(Catch { step: e.step, time: e.time, target: target.clone() }),
            _ => None,
        })
        .collect()
}

/// What the windows of a run say about getting stuck.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionSummary {
    /// Window length used, steps.
    pub window_steps: usize,
    /// Steps whose window is a stall.
    pub stalled_steps: usize,
    /// Steps whose window is a spin.
    pub spinning_steps: usize,
    /// First stalled step.
    pub first_stall: Option<u64>,
    /// First spinning step.
    pub first_spin: Option<u64>,
    /// Longest run of consecutive stalled steps.
    pub longest_stall: usize,
    /// Longest run of consecutive spinning steps.
    pub longest_spin: usize,
}

/// The classification of one window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Moved at least 1 cm.
    Moving,
    /// Neither moved nor turned.
    Stalled,
    /// Turned without moving.
    Spinning,
}

/// Per-step classification of the window of `window_steps` steps ending with step `k` (`None`
/// for the first `window_steps − 1` steps, which have no full window).
pub fn classify(trace: &Trace, window_steps: usize) -> Vec<Option<Motion>> {
    let poses: Vec<_> = trace.poses().collect();
    // Unwrapped heading.
    let mut heading = Vec::with_capacity(poses.len());
    let mut acc = poses.first().map_or(0.0, |p| p.heading);
    for (i, p) in poses.iter().enumerate() {
        if i > 0 {
            acc += wrap_angle(p.heading - poses[i - 1].heading);
        }
        heading.push(acc);
    }
    let w = window_steps.max(1);
    (0..trace.steps.len())
        .map(|k| {
            // Poses `start..=end`: the `w` steps ending with step k.
            let end = k + 1;
            let start = end.checked_sub(w)?;
            let (p0, h0) = (poses[start].position, heading[start]);
            // Moving as soon as one pose is far enough from the first: most windows end early.
            if poses[start..=end].iter().any(|p| (p.position - p0).length() >= STALL_MAX_TRANSLATION_M) {
                return Some(Motion::Moving);
            }
            let turned = heading[start..=end].iter().fold(0.0f64, |r, h| r.max((h - h0).abs()));
            Some(if turned < STALL_MAX_ROTATION_RAD { Motion::Stalled } else { Motion::Spinning })
        })
        .collect()
}

/// Stall and spin statistics with the standard 10 s window.
pub fn motion_summary(trace: &Trace, control_step_s: f64) -> MotionSummary {
    let window_steps = (MOTION_WINDOW_S / control_step_s).ceil() as usize;
    let flags = classify(trace, window_steps);
    let mut s = MotionSummary { window_steps, ..Default::default() };
    let (mut run_stall, mut run_spin) = (0usize, 0usize);
    for (k, f) in flags.iter().enumerate() {
        match f {
            Some(Motion::Stalled) => {
                s.stalled_steps += 1;
                s.first_stall.get_or_insert(k as u64);
                run_stall += 1;
                run_spin = 0;
            }
            Some(Motion::Spinning) => {
                s.spinning_steps += 1;
                s.first_spin.get_or_insert(k as u64);
                run_spin += 1;
                run_stall = 0;
            }
            _ => {
                run_stall = 0;
                run_spin = 0;
            }
        }
        s.longest_stall = s.longest_stall.max(run_stall);
        s.longest_spin = s.longest_spin.max(run_spin);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Pose;
    use crate::trace::StepRecord;
    use modrc_core::WheelSpeeds;

    /// The control step of the test traces, seconds (10 s windows are 20 steps).
    const STEP_S: f64 = 0.5;

    /// A trace through `poses` (the last one is the final pose), one every [`STEP_S`].
    fn trace(poses: &[Pose]) -> Trace {
        let steps = poses[..poses.len() - 1]
            .iter()
            .enumerate()
            .map(|(k, &pose)| StepRecord {
                step: k as u64,
                time: k as f64 * STEP_S,
                pose,
                distances: [0.0; 8],
                camera: [0.0; 8],
                speeds: WheelSpeeds::STOP,
                contact: false,
                collision: None,
                events: Vec::new(),
            })
            .collect();
        Trace { steps, final_pose: poses[poses.len() - 1], ..Trace::default() }
    }

    #[test]
    fn windows_are_moving_stalled_or_spinning_by_their_largest_excursion() {
        // 10 steps driving 3 mm each, 10 standing, 10 turning 0.05 rad each, 10 creeping 0.4 mm
        // each while turning 0.005 rad.
        let mut poses = vec![Pose::new(0.0, 0.0, 0.0)];
        let mut step = |dx: f64, dh: f64| {
            let p = *poses.last().unwrap();
            poses.push(Pose::new(p.position.x + dx, p.position.y, p.heading + dh));
        };
        (0..10).for_each(|_| step(0.003, 0.0));
        (0..10).for_each(|_| step(0.0, 0.0));
        (0..10).for_each(|_| step(0.0, 0.05));
        (0..10).for_each(|_| step(0.0004, 0.005));
        // Windows of 5 steps: window k covers poses k − 4 ..= k + 1.
        let flags = classify(&trace(&poses), 5);
        assert_eq!(flags.len(), 40);
        assert!(flags[..4].iter().all(Option::is_none));
        assert_eq!(flags[4], Some(Motion::Moving)); // 1.5 cm driven
        assert_eq!(flags[9], Some(Motion::Moving));
        assert_eq!(flags[14], Some(Motion::Stalled)); // poses 10..=15, all at x = 3 cm
        assert_eq!(flags[20], Some(Motion::Stalled)); // poses 16..=21: 0.05 rad turned
        assert_eq!(flags[21], Some(Motion::Spinning)); // poses 17..=22: 0.1 rad
        assert_eq!(flags[36], Some(Motion::Stalled)); // 2 mm and 0.025 rad

        // 20-step windows: every one that does not move also turns more than 0.1 rad.
        let summary = motion_summary(&trace(&poses), STEP_S);
        assert_eq!(summary.window_steps, 20);
        assert!(summary.stalled_steps == 0 && summary.spinning_steps > 0, "{summary:?}");
    }
}
