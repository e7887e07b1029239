//! What a run leaves behind: one [`StepRecord`] per control step, with the supervisor's events
//! and the body's collisions.
//!
//! Row `k` holds the state at the *start* of step `k` (time `k · 64 ms`, pose, the senses the
//! controller saw), the speeds applied during the step, and what happened during it (contacts of
//! the motion, then catches and scripted events, which the observation of row `k + 1` reflects).

use modrc_core::WheelSpeeds;

use crate::geometry::Vec2;
use crate::robot::Pose;
use crate::world::Solid;

/// Something the supervisor did.
#[derive(Clone, Debug, PartialEq)]
pub enum EventKind {
    /// The robot came within the catch distance of a present target.
    Catch {
        /// The target's name.
        target: String,
        /// Where it stood, metres.
        position: Vec2,
    },
    /// An object was put (or moved) at a position.
    Placed {
        /// The object's name.
        object: String,
        /// Its new centre, metres.
        position: Vec2,
    },
    /// An object was taken out of the arena.
    Removed {
        /// The object's name.
        object: String,
    },
    /// A placement was postponed because its spot would leave too little room around the robot
    /// (see [`crate::supervisor`]); it is retried every step until it succeeds. A caught target
    /// waiting for its next spot stays where it was meanwhile (a known limit, `docs/placements.md`).
    Deferred {
        /// The object's name.
        object: String,
    },
}

/// A supervisor event with when it happened.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Step during which it happened.
    pub step: u64,
    /// Simulated time at the end of that step, seconds.
    pub time: f64,
    /// What happened.
    pub kind: EventKind,
}

/// The start of a contact between the body and a solid (a contact lasting several steps, e.g.
/// sliding along a wall, is one collision).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Step during which the contact began.
    pub step: u64,
    /// Simulated time at the start of that step, seconds.
    pub time: f64,
    /// Robot centre after the contact was resolved, metres.
    pub position: Vec2,
    /// What was touched.
    pub solid: Solid,
}

/// One control step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    /// Step index from 0.
    pub step: u64,
    /// Time at the start of the step, seconds.
    pub time: f64,
    /// Pose at the start of the step.
    pub pose: Pose,
    /// Distance values read at the start of the step (0..255).
    pub distances: [f32; 8],
    /// Camera blocks read at the start of the step (0/1).
    pub camera: [f32; 8],
    /// Wheel speeds applied during the step, steps/s (after the ±300 limit).
    pub speeds: WheelSpeeds,
    /// Whether the body was in contact with a solid during the step's motion.
    pub contact: bool,
    /// A collision that began during this step.
    pub collision: Option<Collision>,
    /// Supervisor events during this step.
    pub events: Vec<Event>,
}

/// A whole run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Name of the arena.
    pub arena: String,
    /// The run's seed.
    pub seed: u64,
    /// One record per step.
    pub steps: Vec<StepRecord>,
    /// Pose after the last step.
    pub final_pose: Pose,
}

impl Trace {
    /// All collisions, in order.
    pub fn collisions(&self) -> impl Iterator<Item = &Collision> {
        self.steps.iter().filter_map(|s| s.collision.as_ref())
    }

    /// All supervisor events, in order.
    pub fn events(&self) -> impl Iterator<Item = &Event> {
        self.steps.iter().flat_map(|s| &s.events)
    }

    /// The poses at the start of every step, then the final pose.
    pub fn poses(&self) -> impl Iterator<Item = Pose> + '_ {
        self.steps.iter().map(|s| s.pose).chain(std::iter::once(self.final_pose))
    }
}
