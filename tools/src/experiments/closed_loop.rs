//! One robot, one controller, one arena: the closed loop every experiment is made of.
//!
//! [`Agent`] is any controller of the paper — a teacher, a learned module, the learned hierarchy
//! (Fig. 6, stepped through the core's kernels by [`DynHierarchy`]) or the vector method over the
//! teachers or the learned modules. [`run_episode`] drives the simulator with it exactly as the
//! firmware would (observe at the start of a step, command the wheels, step) and, for the
//! hierarchy, records what Fig. 8/9 plot: three S&CM reservoir states and which first-layer
//! module the S&CM's output followed. A run is a pure function of (arena, configuration, seed,
//! agent).

use modrc_core::teacher::{AnyAvoidance, RedSeeker, RedSwitch, RedSwitchParams};
use modrc_core::vector_method::VectorMethod;
use modrc_core::{ControlError, Controller, Observation, WheelSpeeds};
use modrc_sim::geometry::Vec2;
use modrc_sim::{Arena, Pose, RobotSpec, SimConfig, Simulation, Trace};

use crate::dyn_esn::{DynHierarchy, DynModuleController};
use crate::error::ToolError;
use crate::record::{OaTeacher, SensorModel};

/// Which first-layer behaviour the S&CM's output was closer to at a step (Fig. 8's black/gray).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Behaviour {
    /// Closer to the OA module's output.
    ObstacleAvoidance,
    /// Closer to the GS module's output.
    GoalSeeking,
}

/// What the hierarchy did at one step, besides the wheel speeds.
#[derive(Clone, Debug, PartialEq)]
pub struct HierarchyProbe {
    /// The chosen S&CM reservoir states (Fig. 9a), after this step's update.
    pub states: Vec<f32>,
    /// OA, GS and S&CM outputs, normalised unit.
    pub outputs: modrc_core::hierarchy::HierarchyOutputs,
    /// The behaviour the S&CM followed.
    pub behaviour: Behaviour,
}

/// A controller of the paper, ready to drive the robot.
#[derive(Clone, Debug)]
pub enum Agent {
    /// An OA teacher.
    TeacherOa(AnyAvoidance),
    /// The GS teacher (red seeker).
    TeacherGs(RedSeeker),
    /// The S&CM's switch teacher over an OA teacher and the GS teacher.
    TeacherSwitch(RedSwitch<AnyAvoidance, RedSeeker>),
    /// One learned module alone (Fig. 5).
    Module(Box<DynModuleController>),
    /// The learned hierarchy (Fig. 6); `probe` lists the S&CM neurons to record.
    Hierarchy {
        /// The three modules.
        net: Box<DynHierarchy>,
        /// S&CM neuron indices whose states are recorded.
        probe: Vec<usize>,
    },
    /// The vector method over the two teachers.
    VectorTeachers(VectorMethod<AnyAvoidance, RedSeeker>),
    /// The vector method over the two learned modules.
    VectorModules(Box<VectorMethod<DynModuleController, DynModuleController>>),
}

impl Agent {
    /// A short name for tables and file names.
    pub fn name(&self) -> &'static str {
        match self {
            Self::TeacherOa(_) => "teacher-oa",
            Self::TeacherGs(_) => "teacher-gs",
            Self::TeacherSwitch(_) => "teacher-switch",
            Self::Module(_) => "module",
            Self::Hierarchy { .. } => "hierarchy",
            Self::VectorTeachers(_) => "vector-teachers",
            Self::VectorModules(_) => "vector-modules",
        }
    }

    /// The speeds for this step and, for the hierarchy, the probe.
    pub fn act(&mut self, observation: &Observation) -> Result<(WheelSpeeds, Option<HierarchyProbe>), ControlError> {
        match self {
            Self::TeacherOa(c) => Ok((c.control(observation)?, None)),
            Self::TeacherGs(c) => Ok((c.control(observation)?, None)),
            Self::TeacherSwitch(c) => Ok((c.control(observation)?, None)),
            Self::Module(c) => Ok((c.control(observation)?, None)),
            Self::VectorTeachers(c) => Ok((c.control(observation)?, None)),
            Self::VectorModules(c) => Ok((c.control(observation)?, None)),
            Self::Hierarchy { net, probe } => {
                let outputs = net.step(observation)?;
                let speeds = WheelSpeeds::new(
                    modrc_core::normalise::unit_to_speed(outputs.scm[0]),
                    modrc_core::normalise::unit_to_speed(outputs.scm[1]),
                );
                let state = net.scm.reservoir().state();
                let states = probe.iter().map(|&i| state.get(i).copied().unwrap_or(0.0)).collect();
                let gap = |m: [f32; 2]| (m[0] - outputs.scm[0]).powi(2) + (m[1] - outputs.scm[1]).powi(2);
                let behaviour = if gap(outputs.gs) < gap(outputs.oa) {
                    Behaviour::GoalSeeking
                } else {
                    Behaviour::ObstacleAvoidance
                };
                Ok((speeds, Some(HierarchyProbe { states, outputs, behaviour })))
            }
        }
    }

    /// Back to the initial state.
    pub fn reset(&mut self) {
        match self {
            Self::TeacherOa(c) => c.reset(),
            Self::TeacherGs(c) => c.reset(),
            Self::TeacherSwitch(c) => c.reset(),
            Self::Module(c) => c.reset(),
            Self::Hierarchy { net, .. } => net.reset(),
            Self::VectorTeachers(c) => c.reset(),
            Self::VectorModules(c) => c.reset(),
        }
    }
}

/// Seconds per control step of the simulated e-puck (the paper's 64 ms).
pub const CONTROL_STEP_S: f64 = RobotSpec::EPUCK.control_step;

/// When an episode ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stop {
    /// At most this many control steps.
    pub max_steps: usize,
    /// Also stop right after this many catches (`None`: run all steps).
    pub after_catches: Option<u64>,
}

impl Stop {
    /// Exactly `steps` steps.
    pub fn steps(steps: usize) -> Self {
        Self { max_steps: steps, after_catches: None }
    }

    /// Until the first catch, at most `max_steps` steps.
    pub fn first_catch(max_steps: usize) -> Self {
        Self { max_steps, after_catches: Some(1) }
    }

    /// The step limit in seconds of simulated time.
    pub fn limit_s(&self) -> f64 {
        self.max_steps as f64 * CONTROL_STEP_S
    }
}

/// How one run varies with its seed (Table I: "vary the start pose and noise by seed").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    /// Largest offset of the start position along x and y, metres (uniform).
    pub position_m: f64,
    /// Largest offset of the start heading, radians (uniform).
    pub heading_rad: f64,
    /// Gaussian noise on the distance values, 0..255 units.
    pub sensor_noise: f64,
}

impl Perturbation {
    /// No perturbation: the arena's own start pose, noiseless sensors.
    pub const NONE: Self = Self { position_m: 0.0, heading_rad: 0.0, sensor_noise: 0.0 };
}

/// The arena with its start pose moved by the seed's perturbation, kept clear of every solid.
pub fn perturbed_start(arena: &Arena, seed: u64, p: &Perturbation) -> Arena {
    let mut out = arena.clone();
    if p.position_m == 0.0 && p.heading_rad == 0.0 {
        return out;
    }
    let world = arena.initial_world();
    let radius = SimConfig::default().robot.body_radius;
    let mut state = modrc_core::rng::mix64(seed ^ 0x5354_4152_5430_0001);
    let mut uniform = || {
        state = modrc_core::rng::mix64(state.wrapping_add(0x9E37_79B9_7F4A_7C15));
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..64 {
        let pos = arena.start.position + Vec2::new(p.position_m * uniform(), p.position_m * uniform());
        let heading = arena.start.heading + p.heading_rad * uniform();
        if !world.overlaps(pos, radius + 0.01, 0.0) {
            out.start = Pose { position: pos, heading };
            return out;
        }
    }
    out
}

/// A finished run: the simulator's trace and, for the hierarchy, one probe per step.
#[derive(Clone, Debug)]
pub struct Episode {
    /// The trace.
    pub trace: Trace,
    /// Hierarchy probes (empty for other agents).
    pub probes: Vec<HierarchyProbe>,
    /// The control step, seconds.
    pub control_step_s: f64,
    /// The catch distance used, metres.
    pub catch_distance_m: f64,
}

/// Runs `agent` (reset first) in `arena` with `config` and `seed` until `stop`. Fails on an
/// invalid `config` or a controller error (with the step).
pub fn run_episode(
    arena: &Arena,
    config: SimConfig,
    seed: u64,
    agent: &mut Agent,
    stop: Stop,
) -> Result<Episode, ToolError> {
    agent.reset();
    let mut sim = Simulation::with_config(arena, seed, config)?;
    let mut trace =
        Trace { arena: arena.name.clone(), seed, steps: Vec::with_capacity(stop.max_steps), final_pose: sim.pose() };
    let mut probes = Vec::new();
    for _ in 0..stop.max_steps {
        let observation = sim.observe();
        match agent.act(&observation) {
            Ok((speeds, probe)) => {
                trace.steps.push(sim.step(speeds));
                probes.extend(probe);
            }
            Err(error) => {
                trace.final_pose = sim.pose();
                let failed = modrc_sim::RunError { step: sim.step_index(), error, partial: trace };
                return Err(ToolError::Simulation(failed.to_string()));
            }
        }
        if stop.after_catches.is_some_and(|n| sim.catches() >= n) {
            break;
        }
    }
    trace.final_pose = sim.pose();
    Ok(Episode { trace, probes, control_step_s: config.robot.control_step, catch_distance_m: sim.catch_distance() })
}

/// The OA teacher `teacher` with its parameters for `sensors`.
pub fn teacher_oa(teacher: OaTeacher, sensors: SensorModel) -> Agent {
    Agent::TeacherOa(teacher.controller(sensors))
}

/// The GS teacher with default parameters.
pub fn teacher_gs() -> Agent {
    Agent::TeacherGs(RedSeeker::default())
}

/// The S&CM's switch teacher over the OA teacher `teacher` and the GS teacher.
pub fn teacher_switch(teacher: OaTeacher, params: RedSwitchParams, sensors: SensorModel) -> Agent {
    Agent::TeacherSwitch(RedSwitch::new(teacher.controller(sensors), RedSeeker::default(), params))
}

/// The vector method over the OA teacher `teacher` and the GS teacher.
pub fn vector_teachers(teacher: OaTeacher, sensors: SensorModel) -> Agent {
    Agent::VectorTeachers(VectorMethod::new(teacher.controller(sensors), RedSeeker::default()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::evaluate::{run_seeded_with, Conditions};
    use modrc_core::teacher::{WallFollower, WallFollowerParams};

    #[test]
    fn episodes_are_deterministic_and_stop_on_catch() {
        let arena = modrc_sim::builtin::arena("gs-test").unwrap();
        let stop = Stop::first_catch(3000);
        let a = run_episode(&arena, SimConfig::default(), 3, &mut teacher_gs(), stop).unwrap();
        let b = run_episode(&arena, SimConfig::default(), 3, &mut teacher_gs(), stop).unwrap();
        assert_eq!(a.trace, b.trace);
        assert!(a.trace.steps.len() < 3000, "the GS teacher catches the first target");
        assert_eq!(modrc_sim::metrics::catches(&a.trace).len(), 1);
    }

    #[test]
    fn the_switch_teacher_turns_away_where_seeking_and_avoiding_cancel() {
        // Scenario 2 with lobe sensors: the switch teacher sees red over obstacle A's top and
        // heads for it past A's north-west corner, which the lobes see. Without its escape turn
        // seeking and avoiding cancel in front of the corner; with it the robot turns away,
        // follows A round and reaches the object.
        let arena = modrc_sim::builtin::arena("scenario2").unwrap();
        let lobes = Conditions {
            sim: crate::record::SensorModel::Lobe.sim(),
            perturbation: crate::experiments::reproduce::PERTURBATION,
        };
        let reached = |params| {
            let agent = teacher_switch(OaTeacher::WallFollower, params, SensorModel::Lobe);
            (0..10)
                .filter(|&seed| {
                    let e = run_seeded_with(&lobes, &arena, &agent, seed, Stop::first_catch(4000)).unwrap();
                    modrc_sim::metrics::catches(&e.trace).len() == 1
                })
                .count()
        };
        // No search turn, so that every run heads along the north border and meets the corner.
        let no_search = RedSwitchParams { search_share: 0.0, ..RedSwitchParams::DEFAULT };
        let with = reached(no_search);
        let without = reached(RedSwitchParams { escape_turn: 0.0, ..no_search });
        assert!(
            with >= 4 && without == 0,
            "reached in {with} of 10 runs with the escape turn (6 measured), {without} without"
        );
    }

    #[test]
    fn with_a_forward_strip_the_switch_teacher_follows_obstacle_a_round_from_farther_off() {
        // Scenario 2 with the forward strip: with the default follow gate the switch teacher,
        // having turned away from A's west face, runs beside it where following is only partly
        // on; the search turn pulls it off before A's corner and it loops in the open half (1
        // of 10 measured). Following from ≈ 23 cm it keeps A on its left, rounds its corner
        // and sees the object (10 of 10).
        let arena = modrc_sim::builtin::arena("scenario2").unwrap();
        let strip = Conditions {
            sim: SensorModel::FrontStrip.sim(),
            perturbation: crate::experiments::reproduce::PERTURBATION,
        };
        let reached = |follower| {
            let avoid = AnyAvoidance::WallFollower(WallFollower::new(follower));
            let agent = Agent::TeacherSwitch(RedSwitch::new(avoid, RedSeeker::default(), RedSwitchParams::DEFAULT));
            (0..10)
                .filter(|&seed| {
                    let e = run_seeded_with(&strip, &arena, &agent, seed, Stop::first_catch(4000)).unwrap();
                    modrc_sim::metrics::catches(&e.trace).len() == 1 && e.trace.collisions().next().is_none()
                })
                .count()
        };
        let wide = reached(SensorModel::FrontStrip.wall_follower());
        let default = reached(WallFollowerParams::DEFAULT);
        assert_eq!(SensorModel::FrontStrip.wall_follower(), WallFollowerParams::WIDE_FOLLOW_GATE);
        assert!(
            wide >= 9 && default <= 3,
            "reached without a collision in {wide} of 10 runs following from ≈ 23 cm, {default} from ≈ 19 cm"
        );
    }

    #[test]
    fn perturbed_starts_differ_by_seed_and_stay_clear() {
        let arena = modrc_sim::builtin::arena("scenario2").unwrap();
        let p = Perturbation { position_m: 0.05, heading_rad: 0.3, sensor_noise: 0.0 };
        let a = perturbed_start(&arena, 1, &p);
        let b = perturbed_start(&arena, 2, &p);
        assert_ne!(a.start, b.start);
        assert!((a.start.position - arena.start.position).length() <= 0.05 * 2f64.sqrt() + 1e-12);
        assert_eq!(perturbed_start(&arena, 1, &p).start, a.start);
    }
}
