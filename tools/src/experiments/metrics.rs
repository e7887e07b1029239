//! The numbers `modrc run` prints and the reproduction tabulates, computed from a trace with the
//! simulator's own definitions ([`modrc_sim::metrics`]: collisions are contacts begun; a stall is
//! a 10 s window with < 1 cm of translation and < 0.1 rad of rotation, a spin one with < 1 cm of
//! translation and more rotation).

use std::collections::BTreeMap;

use modrc_sim::metrics::{catches, collision_count, distance_travelled, motion_summary};
use modrc_sim::world::Solid;
use modrc_sim::Arena;
use serde::Serialize;

use super::closed_loop::Episode;

/// What happened in one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Arena name.
    pub arena: String,
    /// Controller name.
    pub controller: String,
    /// Run seed.
    pub seed: u64,
    /// Control steps simulated.
    pub steps: usize,
    /// Simulated duration, seconds.
    pub duration_s: f64,
    /// Collisions (contacts begun).
    pub collisions: usize,
    /// Targets caught.
    pub catches: usize,
    /// Step of each catch (the step during which it happened, counted from 0).
    pub catch_steps: Vec<u64>,
    /// Steps between consecutive catches (the first counted from the start).
    pub steps_between_catches: Vec<u64>,
    /// Time to the first catch, seconds (end of the catching step).
    pub time_to_first_catch_s: Option<f64>,
    /// Distance travelled until the first catch, metres.
    pub distance_to_first_catch_m: Option<f64>,
    /// Distance travelled in the whole run, metres.
    pub distance_m: f64,
    /// Steps whose 10 s window is a stall.
    pub stalled_steps: usize,
    /// Steps whose 10 s window is a spin.
    pub spinning_steps: usize,
    /// Longest stall, seconds.
    pub longest_stall_s: f64,
    /// Longest spin, seconds.
    pub longest_spin_s: f64,
    /// Whether any window was a stall.
    pub stalled: bool,
    /// First step whose 10 s window is a stall.
    pub first_stall_step: Option<u64>,
    /// Whether a stall began before the first catch (or at all, without a catch): stopping short
    /// of the target, as opposed to stopping after it.
    pub stalled_before_first_catch: bool,
}

impl RunMetrics {
    /// Measures an episode of `controller`.
    pub fn of(episode: &Episode, controller: &str) -> Self {
        let trace = &episode.trace;
        let dt = episode.control_step_s;
        let caught = catches(trace);
        let catch_steps: Vec<u64> = caught.iter().map(|c| c.step).collect();
        let mut previous = 0;
        let steps_between_catches = catch_steps
            .iter()
            .map(|&s| {
                let d = s + 1 - previous;
                previous = s + 1;
                d
            })
            .collect();
        let distance_to_first_catch_m = caught.first().map(|c| {
            let poses: Vec<_> = trace.poses().take(c.step as usize + 2).collect();
            poses.windows(2).map(|w| (w[1].position - w[0].position).length()).sum()
        });
        let motion = motion_summary(trace, dt);
        Self {
            arena: trace.arena.clone(),
            controller: controller.to_string(),
            seed: trace.seed,
            steps: trace.steps.len(),
            duration_s: trace.steps.len() as f64 * dt,
            collisions: collision_count(trace),
            catches: caught.len(),
            catch_steps,
            steps_between_catches,
            time_to_first_catch_s: caught.first().map(|c| c.time),
            distance_to_first_catch_m,
            distance_m: distance_travelled(trace),
            stalled_steps: motion.stalled_steps,
            spinning_steps: motion.spinning_steps,
            longest_stall_s: motion.longest_stall as f64 * dt,
            longest_spin_s: motion.longest_spin as f64 * dt,
            stalled: motion.stalled_steps > 0,
            first_stall_step: motion.first_stall,
            stalled_before_first_catch: stalled_short(motion.first_stall, caught.first().map(|c| c.step)),
        }
    }

    /// A few human-readable lines.
    pub fn describe(&self) -> String {
        let first = match (self.time_to_first_catch_s, self.distance_to_first_catch_m) {
            (Some(t), Some(d)) => {
                format!("first catch after {} ({t:.1} s) and {d:.2} m", crate::report::minutes_seconds(t))
            }
            _ => "no catch".into(),
        };
        format!(
            "{} in {} (seed {}): {} steps ({:.1} s)\n  collisions {}, catches {} (steps between: {:?}), {first}\n  distance {:.2} m, stalled steps {} (longest {:.1} s), spinning steps {} (longest {:.1} s)",
            self.controller,
            self.arena,
            self.seed,
            self.steps,
            self.duration_s,
            self.collisions,
            self.catches,
            self.steps_between_catches,
            self.distance_m,
            self.stalled_steps,
            self.longest_stall_s,
            self.spinning_steps,
            self.longest_spin_s
        )
    }
}

/// Collisions over `episodes` in `arena` by what was touched: the object's name, or `wall`.
pub fn collisions_by_solid<'a>(
    arena: &Arena,
    episodes: impl IntoIterator<Item = &'a Episode>,
) -> BTreeMap<String, usize> {
    let mut by_solid = BTreeMap::new();
    for c in episodes.into_iter().flat_map(|e| e.trace.collisions()) {
        let name = match c.solid {
            Solid::Object(i) => arena.objects.get(i).map_or_else(|| format!("object {i}"), |o| o.name.clone()),
            Solid::Wall(_) => "wall".to_string(),
        };
        *by_solid.entry(name).or_insert(0) += 1;
    }
    by_solid
}

/// Whether the first stall (a window start, step) came before the first catch (step), or at all
/// in a run without one.
fn stalled_short(first_stall: Option<u64>, first_catch: Option<u64>) -> bool {
    match (first_stall, first_catch) {
        (Some(stall), Some(catch)) => stall < catch,
        (stall, _) => stall.is_some(),
    }
}

/// The trace as CSV: step, time, pose, distances, camera, speeds, contact, events.
pub fn trace_csv(episode: &Episode) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("step,time_s,x_m,y_m,heading_rad");
    for i in 0..8 {
        let _ = write!(s, ",d{i}");
    }
    for i in 0..8 {
        let _ = write!(s, ",c{i}");
    }
    s.push_str(",left_steps_s,right_steps_s,contact,behaviour,events\n");
    for (k, r) in episode.trace.steps.iter().enumerate() {
        let _ = write!(
            s,
            "{},{:.3},{:.5},{:.5},{:.5}",
            r.step, r.time, r.pose.position.x, r.pose.position.y, r.pose.heading
        );
        for v in r.distances.iter().chain(&r.camera) {
            let _ = write!(s, ",{v}");
        }
        let behaviour = match episode.probes.get(k).map(|p| p.behaviour) {
            Some(super::closed_loop::Behaviour::ObstacleAvoidance) => "oa",
            Some(super::closed_loop::Behaviour::GoalSeeking) => "gs",
            None => "",
        };
        let events: Vec<String> = r.events.iter().map(|e| format!("{:?}", e.kind).replace([',', '\n'], " ")).collect();
        let _ = writeln!(
            s,
            ",{},{},{},{behaviour},{}",
            r.speeds.left,
            r.speeds.right,
            u8::from(r.contact),
            events.join(";")
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::super::closed_loop::{run_episode, teacher_gs, teacher_oa, Stop};
    use super::*;
    use crate::record::{OaTeacher, SensorModel};

    #[test]
    fn a_stall_counts_as_short_of_the_target_only_before_the_first_catch() {
        assert!(stalled_short(Some(10), Some(11)));
        assert!(!stalled_short(Some(11), Some(11)) && !stalled_short(Some(500), Some(11)));
        assert!(stalled_short(Some(3), None));
        assert!(!stalled_short(None, None) && !stalled_short(None, Some(4)));
        // The GS teacher stops in front of a target it can never catch: stalled short of it.
        let mut arena = modrc_sim::builtin::arena("gs-train").unwrap();
        arena.catch_distance = 1e-6;
        let e = run_episode(&arena, Default::default(), 1, &mut teacher_gs(), Stop::steps(1500)).unwrap();
        let m = RunMetrics::of(&e, "teacher-gs");
        assert_eq!(m.catches, 0);
        assert!(m.stalled && m.stalled_before_first_catch && m.first_stall_step.is_some(), "{m:?}");
    }

    #[test]
    fn teacher_metrics_in_the_gs_test_room() {
        let arena = modrc_sim::builtin::arena("gs-test").unwrap();
        let e = run_episode(&arena, Default::default(), 1, &mut teacher_gs(), Stop::steps(3000)).unwrap();
        let m = RunMetrics::of(&e, "teacher-gs");
        assert!(m.catches >= 1);
        assert_eq!(m.catch_steps.len(), m.catches);
        assert_eq!(m.steps_between_catches.iter().sum::<u64>(), m.catch_steps.last().unwrap() + 1);
        assert!(m.distance_to_first_catch_m.unwrap() <= m.distance_m);
        let csv = trace_csv(&e);
        assert_eq!(csv.lines().count(), 3001);
        assert_eq!(csv.lines().nth(1).unwrap().split(',').count(), csv.lines().next().unwrap().split(',').count());
    }

    #[test]
    fn oa_teacher_does_not_collide_or_stall() {
        let arena = modrc_sim::builtin::arena("oa-test").unwrap();
        let e = run_episode(
            &arena,
            Default::default(),
            1,
            &mut teacher_oa(OaTeacher::default(), SensorModel::SingleRay),
            Stop::steps(2000),
        )
        .unwrap();
        let m = RunMetrics::of(&e, "teacher-oa");
        assert_eq!(m.collisions, 0);
        assert!(!m.stalled);
        assert!(m.distance_m > 2.0, "{}", m.distance_m);
    }
}
