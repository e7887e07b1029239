//! The supervisor: runs an arena's script — target routes and catches, scripted events, shuffled
//! objects — after each control step, and reports what it did.
//!
//! Order within a step (after the motion): catches, then target appear/disappear steps, then
//! scripted events of the step, then shuffles, then retries of deferred placements. A placement
//! never puts a solid onto the robot: while its spot would leave less than [`PLACEMENT_MARGIN`]
//! around the robot body it is deferred and retried every step, earliest first. Randomness
//! (shuffle moments and spots) comes from the run's seed only.
//!
//! Known limits, kept for now because fixing them changes the recorded S&CM demonstrations and
//! with them the pipeline's choices (`docs/placements.md`): a caught target whose next spot is
//! deferred stays where it was meanwhile and can be caught there again, and a placement does not
//! look at other objects, so the red object can appear inside `scm-train`'s shuffled cube.

use modrc_core::rng::{mix64, SplitMix64};
use rand_core::RngCore;

use crate::arena::{Action, Arena, ScriptedEvent, Shuffle, TargetRoute};
use crate::geometry::Vec2;
use crate::trace::{Event, EventKind};
use crate::world::{Solid, World};

/// Free space (m) a placed object must leave around the robot body.
pub const PLACEMENT_MARGIN: f64 = 0.10;
/// Attempts to find a free random spot before a shuffle gives up until its next moment.
const SHUFFLE_TRIES: usize = 64;

#[derive(Clone, Debug)]
struct RouteState {
    route: TargetRoute,
    /// Index into `route.positions` of the current (or next) position.
    index: usize,
    /// No more catches: removed after the last position, or disappeared.
    finished: bool,
}

#[derive(Clone, Debug)]
struct ShuffleState {
    shuffle: Shuffle,
    next_step: u64,
}

/// Runs the script of one arena.
#[derive(Clone, Debug)]
pub struct Supervisor {
    catch_distance: f64,
    routes: Vec<RouteState>,
    events: Vec<ScriptedEvent>,
    shuffles: Vec<ShuffleState>,
    /// Placements waiting for their spot, in the order they were deferred.
    deferred: Vec<(usize, Vec2)>,
    /// What [`Self::start`] did, reported with the first step.
    start_events: Vec<Event>,
    rng: SplitMix64,
    catches: u64,
}

/// Uniform in `[0, 1)`, 53 bits.
pub(crate) fn uniform(rng: &mut SplitMix64) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn draw_interval(rng: &mut SplitMix64, (lo, hi): (u64, u64)) -> u64 {
    lo + rng.next_u64() % (hi - lo + 1)
}

/// Whether object `object` cannot be put at `at` now: it would leave less than
/// [`PLACEMENT_MARGIN`] around the robot body (`robot` centre, `body_radius`).
fn is_blocked(world: &World, object: usize, at: Vec2, (robot, body_radius): (Vec2, f64)) -> bool {
    world.objects()[object].shape.distance(at, robot) < body_radius + PLACEMENT_MARGIN
}

impl Supervisor {
    /// The supervisor of `arena` for a run seeded with `seed`, with the catch distance `catch_distance`.
    pub fn new(arena: &Arena, seed: u64, catch_distance: f64) -> Self {
        let mut rng = SplitMix64::new(mix64(seed ^ 0x5355_5045_5256_4953));
        let shuffles = arena
            .shuffles
            .iter()
            .map(|s| ShuffleState { shuffle: *s, next_step: draw_interval(&mut rng, s.every) })
            .collect();
        let routes = arena.routes.iter().map(|r| RouteState { route: r.clone(), index: 0, finished: false }).collect();
        Self {
            catch_distance,
            routes,
            events: arena.events.clone(),
            shuffles,
            deferred: Vec::new(),
            start_events: Vec::new(),
            rng,
            catches: 0,
        }
    }

    /// Catch distance in use: robot centre to target surface, metres.
    pub fn catch_distance(&self) -> f64 {
        self.catch_distance
    }

    /// Number of catches so far.
    pub fn catches(&self) -> u64 {
        self.catches
    }

    /// Applies step-0 events (before the first observation). What they did (placed, removed,
    /// deferred) is reported, as of step 0, at the head of the first [`Self::after_step`]'s events.
    pub fn start(&mut self, world: &mut World, robot: Vec2, body_radius: f64) {
        let mut out = std::mem::take(&mut self.start_events);
        self.scripted(0, world, robot, body_radius, 0.0, &mut out);
        self.start_events = out;
    }

    fn place(
        &mut self,
        world: &mut World,
        object: usize,
        at: Vec2,
        robot: (Vec2, f64),
        when: (u64, f64),
        out: &mut Vec<Event>,
    ) {
        // A new placement replaces one still waiting, and queues behind the others.
        self.deferred.retain(|(o, _)| *o != object);
        if is_blocked(world, object, at, robot) {
            self.deferred.push((object, at));
            let name = world.objects()[object].name.clone();
            out.push(Event { step: when.0, time: when.1, kind: EventKind::Deferred { object: name } });
            return;
        }
        world.set_object(object, Some(at));
        let name = world.objects()[object].name.clone();
        out.push(Event { step: when.0, time: when.1, kind: EventKind::Placed { object: name, position: at } });
    }

    fn remove(&mut self, world: &mut World, object: usize, when: (u64, f64), out: &mut Vec<Event>) {
        self.deferred.retain(|(o, _)| *o != object);
        if world.objects()[object].present {
            world.set_object(object, None);
            let name = world.objects()[object].name.clone();
            out.push(Event { step: when.0, time: when.1, kind: EventKind::Removed { object: name } });
        }
    }

    fn scripted(&mut self, at_step: u64, world: &mut World, robot: Vec2, r: f64, time: f64, out: &mut Vec<Event>) {
        let when = (at_step.saturating_sub(1), time);
        for i in 0..self.routes.len() {
            let (object, appear, disappear, first) = {
                let s = &self.routes[i];
                (s.route.object, s.route.appear_step, s.route.disappear_step, s.route.positions[0])
            };
            if appear == at_step && at_step > 0 && !self.routes[i].finished {
                self.place(world, object, first, (robot, r), when, out);
            }
            if disappear == Some(at_step) {
                self.routes[i].finished = true;
                self.remove(world, object, when, out);
            }
        }
        for k in 0..self.events.len() {
            let e = self.events[k];
            if e.step != at_step {
                continue;
            }
            match e.action {
                Action::Place(p) => self.place(world, e.object, p, (robot, r), when, out),
                Action::Remove => self.remove(world, e.object, when, out),
            }
        }
    }

    /// Runs the script after the motion of step `step` (so before the observation of `step + 1`);
    /// `time` is the simulated time at the end of the step. Returns the events that happened.
    pub fn after_step(&mut self, step: u64, time: f64, world: &mut World, robot: Vec2, body_radius: f64) -> Vec<Event> {
        // Empty (and without an allocation) after the first step.
        let mut out = std::mem::take(&mut self.start_events);
        let when = (step, time);
        // Catches.
        for i in 0..self.routes.len() {
            let object = self.routes[i].route.object;
            let o = &world.objects()[object];
            if self.routes[i].finished || !o.present || o.distance_to(robot) > self.catch_distance {
                continue;
            }
            let (name, position) = (o.name.clone(), o.center);
            self.catches += 1;
            out.push(Event { step, time, kind: EventKind::Catch { target: name, position } });
            let state = &mut self.routes[i];
            state.index += 1;
            if state.index >= state.route.positions.len() {
                if state.route.cycle {
                    state.index = 0;
                } else {
                    state.finished = true;
                }
            }
            if state.finished {
                self.remove(world, object, when, &mut out);
            } else {
                let next = state.route.positions[state.index];
                self.place(world, object, next, (robot, body_radius), when, &mut out);
            }
        }
        // Scripted appearances, disappearances and events take effect before step + 1.
        self.scripted(step + 1, world, robot, body_radius, time, &mut out);
        // Shuffles.
        for i in 0..self.shuffles.len() {
            if self.shuffles[i].next_step != step + 1 {
                continue;
            }
            let s = self.shuffles[i].shuffle;
            self.shuffles[i].next_step = step + 1 + draw_interval(&mut self.rng, s.every);
            let shape = world.objects()[s.object].shape;
            let mut spot = None;
            for _ in 0..SHUFFLE_TRIES {
                let c = Vec2::new(
                    s.region_min.x + uniform(&mut self.rng) * (s.region_max.x - s.region_min.x),
                    s.region_min.y + uniform(&mut self.rng) * (s.region_max.y - s.region_min.y),
                );
                let clear_of_robot = shape.distance(c, robot) >= body_radius + s.clearance;
                // The object's bounding circle must keep `clearance` from every other solid.
                let reach = shape.bounding_radius() + s.clearance;
                let clear_of_solids = !world.overlaps_except(c, reach, 0.0, Some(Solid::Object(s.object)));
                if clear_of_robot && clear_of_solids {
                    spot = Some(c);
                    break;
                }
            }
            if let Some(c) = spot {
                self.place(world, s.object, c, (robot, body_radius), when, &mut out);
            }
        }
        // Deferred placements, earliest first.
        let mut k = 0;
        while k < self.deferred.len() {
            let (object, at) = self.deferred[k];
            if is_blocked(world, object, at, (robot, body_radius)) {
                k += 1;
                continue;
            }
            self.deferred.remove(k);
            world.set_object(object, Some(at));
            let name = world.objects()[object].name.clone();
            out.push(Event { step, time, kind: EventKind::Placed { object: name, position: at } });
        }
        out
    }
}
