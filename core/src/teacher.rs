//! §IV teacher controllers: obstacle avoidance, red-target goal seeking, and a switch between them.
//!
//! The teachers generate the demonstrations the networks imitate, so each is a deliberately simple
//! function of the senses (one sense for a primitive behaviour), with at most one bit of memory:
//!
//! * [`BraitenbergAvoidance`] (OA) reads only the 8 long-range distance values (0..255). It cruises
//!   forward, turns away from obstacles ahead-left/ahead-right and **backs away** (negative wheel
//!   speeds) from an obstacle straight ahead, unless something is close behind. Its memory is the
//!   direction it turns while something is in front or while it is nearly stopped, chosen when that
//!   begins, so it neither dithers in front of a wall nor freezes where the pushes balance. A
//!   symmetric obstacle straight ahead makes it reverse almost straight back (only the small
//!   `turn_front` term turns it), and a narrow pocket — both front diagonals close — brakes hard
//!   (`brake_squeeze`) while a corridor with one close side does not. That is what lets the vector
//!   method's two commands cancel in front of a target among obstacles (Fig. 10b).
//! * [`SmoothAvoidance`] is an OA teacher designed to be *learnable*: a memoryless, smooth
//!   Braitenberg vehicle (logistic proximities, a soft speed limit) whose ties always break
//!   clockwise, so it has no standstill to settle in and gives the same readings the same label.
//!   `BraitenbergAvoidance`'s remembered turn gives the same readings opposite labels, and its
//!   imitation freezes where they average out. It is not the default: with it (and the simulator's
//!   pose-continuous `DistanceSensorSpec::CONE` sensors) the learned OA drives without collisions
//!   or stalls, but it explores less and the vector method built on it no longer stalls in the
//!   risky configuration (`docs/oa-teacher.md`).
//! * [`WallFollower`] is a memoryless OA teacher that also *explores*: it reacts late and holds a
//!   wall on its left, so it runs along borders and through gaps. Recorded with action noise and
//!   trained with noise on `y_prev`, its imitation explores most and almost never stalls, but
//!   still brushes corners (`docs/oa-teacher.md`). The shipped hierarchy's OA module imitates it;
//!   the paper's recipe (Fig. 5a) and the CLI's default OA teacher stay `BraitenbergAvoidance`.
//! * [`AnyAvoidance`] holds any one of the three OA teachers, for a choice made at run time.
//! * [`RedSeeker`] (GS) reads only the 8 camera blocks. It rotates in place while no block is red
//!   (towards the side where red was last seen), drives towards red keeping the red blocks centred,
//!   and stops once at least [`RedSeekerParams::stop_blocks`] blocks are red — the target then
//!   fills that much of the view, which is how it judges distance from the camera alone.
//! * [`RedSwitch`] is the S&CM's own teacher, for demonstrating the switch rather than building
//!   it from the two primitive demonstrations (Fig. 7): goal seeking while red is in view and
//!   nothing is close ahead, avoidance otherwise, with a share of the search turn while no red
//!   is in view, and a clockwise escape turn where the two would cancel to a standstill.
//!
//! All return speeds limited to ±their parameters' `max_speed` ([`MAX_WHEEL_SPEED`] by default),
//! never panic, and reject non-finite input with [`ControlError`] without changing their memory.

use crate::controller::{ControlError, Controller, Observation, WheelSpeeds, CAMERA_BLOCKS};
use crate::normalise::MAX_WHEEL_SPEED;

mod red_switch;
mod wall_follower;
pub use red_switch::{RedSwitch, RedSwitchParams};
pub use wall_follower::{WallFollower, WallFollowerParams};

/// Index of the forward distance sensor; the others follow counter-clockwise every 45°.
const FRONT: usize = 0;
const FRONT_LEFT: usize = 1;
const LEFT: usize = 2;
const REAR_LEFT: usize = 3;
const REAR: usize = 4;
const REAR_RIGHT: usize = 5;
const RIGHT: usize = 6;
const FRONT_RIGHT: usize = 7;

/// Parameters of [`BraitenbergAvoidance`]. Speeds in steps/s; sensor values on the raw 0..255 scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BraitenbergParams {
    /// Forward speed with nothing in range.
    pub cruise: f32,
    /// Raw value at which a sensor starts to count; proximity `p = (raw − onset) / (255 − onset)`,
    /// clamped to 0..1. The default 160 is ≈ 32 cm from the body surface with the paper's
    /// linear 4–80 cm sensors.
    pub onset: f32,
    /// Forward speed removed per unit of front proximity: with `brake_front > cruise` the robot
    /// reverses when an obstacle is straight ahead and close.
    pub brake_front: f32,
    /// Forward speed removed per unit of front-left plus front-right proximity.
    pub brake_diagonal: f32,
    /// Forward speed removed per unit of front-left *times* front-right proximity: a gap closing
    /// in on both sides (a narrow pocket) brakes much harder than one close side (a corridor).
    pub brake_squeeze: f32,
    /// Turn (half the wheel-speed difference) per unit of front-left − front-right proximity.
    pub turn_diagonal: f32,
    /// Turn per unit of left − right proximity.
    pub turn_side: f32,
    /// Turn per unit of front proximity, in the remembered direction.
    pub turn_front: f32,
    /// Forward speeds within ±this count as nearly stopped (a Braitenberg standstill).
    pub escape_band: f32,
    /// Extra turn when fully stopped, in the remembered direction, fading out at ±`escape_band`.
    pub turn_escape: f32,
    /// The remembered turn direction is forgotten once the front is clear and the forward speed
    /// is back above this.
    pub release_speed: f32,
    /// A side push (turn) stronger than this against the remembered direction replaces it.
    pub turn_override: f32,
    /// Each wheel is limited to ±`max_speed` (≤ [`MAX_WHEEL_SPEED`] is sensible).
    pub max_speed: f32,
}

impl BraitenbergParams {
    /// The defaults used for the built-in arenas.
    pub const DEFAULT: Self = Self {
        cruise: 250.0,
        onset: 160.0,
        brake_front: 500.0,
        brake_diagonal: 100.0,
        brake_squeeze: 300.0,
        turn_diagonal: 220.0,
        turn_side: 90.0,
        turn_front: 120.0,
        escape_band: 60.0,
        turn_escape: 150.0,
        release_speed: 150.0,
        turn_override: 100.0,
        max_speed: MAX_WHEEL_SPEED,
    };
}

impl Default for BraitenbergParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Which way a teacher turns: counter-clockwise (left) or clockwise (right).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Turn {
    /// Counter-clockwise: the right wheel faster.
    Left,
    /// Clockwise: the left wheel faster.
    Right,
}

impl Turn {
    fn sign(self) -> f32 {
        match self {
            Self::Left => 1.0,
            Self::Right => -1.0,
        }
    }
}

/// The OA teacher: a Braitenberg vehicle on the 8 long-range sensors that backs away from walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BraitenbergAvoidance {
    /// The parameters.
    pub params: BraitenbergParams,
    /// The turn chosen when something appeared in front or the robot nearly stopped; `None` again
    /// once the front is clear and the forward speed is back to `release_speed`.
    front_turn: Option<Turn>,
}

impl BraitenbergAvoidance {
    /// A teacher with the given parameters and a clear memory.
    pub const fn new(params: BraitenbergParams) -> Self {
        Self { params, front_turn: None }
    }

    fn proximity(&self, raw: f32) -> f32 {
        let span = 255.0 - self.params.onset;
        if span <= 0.0 {
            return 0.0;
        }
        ((raw - self.params.onset) / span).clamp(0.0, 1.0)
    }

    /// The speeds for raw distance values (0..255), updating the turn memory.
    fn speeds(&mut self, raw: &[f32; 8]) -> WheelSpeeds {
        let p = raw.map(|r| self.proximity(r));
        let q = &self.params;
        let (fl, fr) = (p[FRONT_LEFT], p[FRONT_RIGHT]);
        let mut forward =
            q.cruise - q.brake_front * p[FRONT] - q.brake_diagonal * (fl + fr) - q.brake_squeeze * fl * fr;
        if forward < 0.0 {
            // Never reverse into something behind.
            let rear = p[REAR].max(p[REAR_LEFT]).max(p[REAR_RIGHT]);
            forward *= 1.0 - rear;
        }
        // Braitenberg part: turn away from the nearer side (positive = counter-clockwise).
        let side_turn = q.turn_diagonal * (p[FRONT_RIGHT] - p[FRONT_LEFT]) + q.turn_side * (p[RIGHT] - p[LEFT]);
        let nearly_stopped = forward.abs() < q.escape_band;
        if p[FRONT] <= 0.0 && !nearly_stopped {
            // Plain Braitenberg. The remembered turn is forgotten only once clearly free again, so
            // a ray grazing an edge (the front flickering on and off) cannot flip it.
            if forward >= q.release_speed {
                self.front_turn = None;
            }
            return WheelSpeeds::new(forward - side_turn, forward + side_turn).limited(q.max_speed);
        }
        // Something ahead, or nearly stopped: commit to one turn direction — chosen when this
        // began, the way the sides push, else towards the freer side, else right — so balanced or
        // flickering pushes can neither cancel the turn nor make it dither.
        let mut dir = *self.front_turn.get_or_insert_with(|| {
            let (left, right) = (p[FRONT_LEFT] + p[LEFT], p[FRONT_RIGHT] + p[RIGHT]);
            if side_turn > 0.0 || (side_turn == 0.0 && right > left) {
                Turn::Left
            } else {
                Turn::Right
            }
        });
        // A strong side push against the remembered direction wins (never turn into a near side).
        if side_turn * dir.sign() < -q.turn_override {
            dir = if side_turn > 0.0 { Turn::Left } else { Turn::Right };
            self.front_turn = Some(dir);
        }
        let escape = if nearly_stopped { q.turn_escape * (1.0 - forward.abs() / q.escape_band) } else { 0.0 };
        let turn = side_turn.abs().max(q.turn_front * p[FRONT] + escape) * dir.sign();
        WheelSpeeds::new(forward - turn, forward + turn).limited(q.max_speed)
    }
}

impl Default for BraitenbergAvoidance {
    fn default() -> Self {
        Self::new(BraitenbergParams::DEFAULT)
    }
}

impl Controller for BraitenbergAvoidance {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        observation.check_distances()?;
        Ok(self.speeds(&observation.distances))
    }

    fn reset(&mut self) {
        self.front_turn = None;
    }
}

/// Parameters of [`SmoothAvoidance`]. Speeds in steps/s; sensor values on the raw 0..255 scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothAvoidanceParams {
    /// Forward speed with nothing near, before the soft limit (250 → 204 steps/s).
    pub cruise: f32,
    /// Raw value at which a sensor's proximity is ½: `p = 1 / (1 + exp(−(raw − centre) / width))`.
    /// The default 175 is ≈ 28 cm from the body surface with the paper's linear 4–80 cm sensors.
    pub proximity_centre: f32,
    /// Raw units per e-fold of the proximity's logistic (its softness).
    pub proximity_width: f32,
    /// Forward speed removed per unit of front proximity (more than `cruise`: it backs away).
    pub brake_front: f32,
    /// Forward speed removed per unit of front-left plus front-right proximity.
    pub brake_diagonal: f32,
    /// Forward speed added per unit of rear proximity (half that for each rear diagonal), so it
    /// does not back into something behind.
    pub push_rear: f32,
    /// Turn (half the wheel-speed difference) per unit of front-right − front-left proximity.
    pub turn_diagonal: f32,
    /// Turn per unit of right − left proximity.
    pub turn_side: f32,
    /// Clockwise turn per unit of front proximity (the tie-break in front of a wall).
    pub turn_front: f32,
    /// Clockwise turn in place when slow: `escape_turn · logistic((escape_speed − forward) /
    /// escape_width)`. Larger than `turn_diagonal + turn_side`, so no side push can cancel it.
    pub escape_turn: f32,
    /// Forward speed at which the escape turn is half on.
    pub escape_speed: f32,
    /// Speed units per e-fold of the escape's logistic.
    pub escape_width: f32,
    /// Each wheel is limited softly, `max_speed · tanh(v / max_speed)` (≤ [`MAX_WHEEL_SPEED`]).
    pub max_speed: f32,
}

impl SmoothAvoidanceParams {
    /// The defaults: collision- and stall-free in every built-in arena.
    pub const DEFAULT: Self = Self {
        cruise: 250.0,
        proximity_centre: 175.0,
        proximity_width: 25.0,
        brake_front: 450.0,
        brake_diagonal: 150.0,
        push_rear: 200.0,
        turn_diagonal: 220.0,
        turn_side: 90.0,
        turn_front: 150.0,
        escape_turn: 350.0,
        escape_speed: 80.0,
        escape_width: 30.0,
        max_speed: MAX_WHEEL_SPEED,
    };
}

impl Default for SmoothAvoidanceParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `1 / (1 + e^(−x))`.
fn logistic(x: f32) -> f32 {
    1.0 / (1.0 + libm::expf(-x))
}

/// Wheel speeds for `forward` and `turn` (counter-clockwise positive), each wheel limited softly
/// to `max · tanh(v / max)`.
fn soft_limited(forward: f32, turn: f32, max: f32) -> WheelSpeeds {
    let limit = max.max(f32::MIN_POSITIVE);
    let soft = |v: f32| limit * libm::tanhf(v / limit);
    WheelSpeeds::new(soft(forward - turn), soft(forward + turn))
}

/// A learnable OA teacher: a smooth, memoryless Braitenberg vehicle on the 8 long-range sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SmoothAvoidance {
    /// The parameters.
    pub params: SmoothAvoidanceParams,
}

impl SmoothAvoidance {
    /// A teacher with the given parameters.
    pub const fn new(params: SmoothAvoidanceParams) -> Self {
        Self { params }
    }

    /// The speeds for raw distance values (0..255).
    fn speeds(&self, raw: &[f32; 8]) -> WheelSpeeds {
        let q = &self.params;
        let p = raw.map(|r| logistic((r - q.proximity_centre) / q.proximity_width.max(f32::MIN_POSITIVE)));
        let forward = q.cruise - q.brake_front * p[FRONT] - q.brake_diagonal * (p[FRONT_LEFT] + p[FRONT_RIGHT])
            + q.push_rear * (p[REAR] + 0.5 * (p[REAR_LEFT] + p[REAR_RIGHT]));
        // Positive = counter-clockwise (left): away from the nearer right side.
        let side_turn = q.turn_diagonal * (p[FRONT_RIGHT] - p[FRONT_LEFT]) + q.turn_side * (p[RIGHT] - p[LEFT]);
        let slow = logistic((q.escape_speed - forward) / q.escape_width.max(f32::MIN_POSITIVE));
        let turn = side_turn - q.turn_front * p[FRONT] - q.escape_turn * slow;
        soft_limited(forward, turn, q.max_speed)
    }
}

impl Controller for SmoothAvoidance {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        observation.check_distances()?;
        Ok(self.speeds(&observation.distances))
    }
}

/// One of the OA teachers, chosen at run time (e.g. by a command-line flag).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyAvoidance {
    /// [`BraitenbergAvoidance`] (the default).
    Braitenberg(BraitenbergAvoidance),
    /// [`SmoothAvoidance`].
    Smooth(SmoothAvoidance),
    /// [`WallFollower`].
    WallFollower(WallFollower),
}

impl Default for AnyAvoidance {
    fn default() -> Self {
        Self::Braitenberg(BraitenbergAvoidance::default())
    }
}

impl Controller for AnyAvoidance {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        match self {
            Self::Braitenberg(t) => t.control(observation),
            Self::Smooth(t) => t.control(observation),
            Self::WallFollower(t) => t.control(observation),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Braitenberg(t) => t.reset(),
            Self::Smooth(t) => t.reset(),
            Self::WallFollower(t) => t.reset(),
        }
    }
}

/// Parameters of [`RedSeeker`]. Speeds in steps/s; offsets in blocks from the image centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RedSeekerParams {
    /// Rotation speed of each wheel (opposite signs) while no red is visible.
    pub search: f32,
    /// Forward speed with red centred.
    pub cruise: f32,
    /// Turn (half the wheel-speed difference) per block of offset of the red blocks' centre.
    pub turn_gain: f32,
    /// Forward speed removed per block of offset.
    pub slow_per_block: f32,
    /// Stop once at least this many blocks are red: the target is then close (its apparent width
    /// grows as it nears). Must be reached inside the supervisor's catch distance.
    pub stop_blocks: usize,
    /// Direction of the first search, before any red has been seen.
    pub first_search: Turn,
    /// Each wheel is limited to ±`max_speed`.
    pub max_speed: f32,
}

impl RedSeekerParams {
    /// The defaults used for the built-in arenas.
    pub const DEFAULT: Self = Self {
        search: 150.0,
        cruise: 250.0,
        turn_gain: 60.0,
        slow_per_block: 40.0,
        stop_blocks: 4,
        first_search: Turn::Right,
        max_speed: MAX_WHEEL_SPEED,
    };
}

impl Default for RedSeekerParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The GS teacher: camera blocks only; search, approach keeping red centred, stop when close.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RedSeeker {
    /// The parameters.
    pub params: RedSeekerParams,
    /// Side where red was last seen, the direction of the next search.
    last_seen: Turn,
}

impl RedSeeker {
    /// A teacher with the given parameters and a clear memory.
    pub const fn new(params: RedSeekerParams) -> Self {
        Self { params, last_seen: params.first_search }
    }

    /// The speeds for camera blocks (≥ 0.5 counts as red), updating the search memory.
    fn speeds(&mut self, camera: &[f32; CAMERA_BLOCKS]) -> WheelSpeeds {
        let q = &self.params;
        let (mut count, mut index_sum) = (0usize, 0.0f32);
        for (i, &b) in camera.iter().enumerate() {
            if b >= 0.5 {
                count += 1;
                index_sum += i as f32;
            }
        }
        if count == 0 {
            let s = q.search * self.last_seen.sign();
            return WheelSpeeds::new(-s, s).limited(q.max_speed);
        }
        // Offset of the red blocks' centre from the image centre (3.5), in blocks; negative = left.
        let offset = index_sum / count as f32 - (CAMERA_BLOCKS as f32 - 1.0) / 2.0;
        if offset < 0.0 {
            self.last_seen = Turn::Left;
        } else if offset > 0.0 {
            self.last_seen = Turn::Right;
        }
        if count >= q.stop_blocks {
            return WheelSpeeds::STOP;
        }
        let forward = q.cruise - q.slow_per_block * offset.abs();
        let turn = -q.turn_gain * offset;
        WheelSpeeds::new(forward - turn, forward + turn).limited(q.max_speed)
    }
}

impl Default for RedSeeker {
    fn default() -> Self {
        Self::new(RedSeekerParams::DEFAULT)
    }
}

impl Controller for RedSeeker {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        observation.check_camera()?;
        Ok(self.speeds(&observation.camera))
    }

    fn reset(&mut self) {
        self.last_seen = self.params.first_search;
    }
}

/// The slowest command (the faster wheel's |speed|, steps/s) of `teacher` over every combination
/// of `levels` on the 8 sensors, checking each command's limits on the way.
#[cfg(test)]
fn slowest_command(levels: &[f32; 5], teacher: fn([f32; 8]) -> WheelSpeeds) -> f32 {
    let mut slowest = f32::INFINITY;
    for code in 0..levels.len().pow(8) {
        let mut d = [0.0; 8];
        let mut c = code;
        for v in d.iter_mut() {
            *v = levels[c % levels.len()];
            c /= levels.len();
        }
        let s = teacher(d);
        assert!(s.left.abs() <= MAX_WHEEL_SPEED && s.right.abs() <= MAX_WHEEL_SPEED, "{d:?}: {s:?}");
        slowest = slowest.min(s.left.abs().max(s.right.abs()));
    }
    slowest
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(distances: [f32; 8], camera: [f32; 8]) -> Observation {
        Observation { distances, camera }
    }

    fn oa(distances: [f32; 8]) -> WheelSpeeds {
        BraitenbergAvoidance::default().control(&obs(distances, [0.0; 8])).unwrap()
    }

    fn gs(camera: [f32; 8]) -> WheelSpeeds {
        RedSeeker::default().control(&obs([0.0; 8], camera)).unwrap()
    }

    #[test]
    fn oa_cruises_forward_when_clear() {
        let s = oa([0.0; 8]);
        assert_eq!(s, WheelSpeeds::new(250.0, 250.0));
        // Far obstacles (below the onset) are ignored.
        assert_eq!(oa([150.0; 8]), s);
    }

    #[test]
    fn oa_backs_away_from_a_frontal_obstacle() {
        let mut d = [0.0; 8];
        d[FRONT] = 255.0;
        let s = oa(d);
        assert!(s.left + s.right < 0.0, "must reverse: {s:?}");
        assert!(s.left < 0.0 || s.right < 0.0);
    }

    #[test]
    fn oa_does_not_reverse_into_something_behind() {
        let mut d = [0.0; 8];
        d[FRONT] = 255.0;
        d[REAR] = 255.0;
        let s = oa(d);
        assert!(s.left + s.right >= 0.0, "{s:?}");
        assert_ne!(s.left, s.right, "it still turns");
    }

    #[test]
    fn both_oa_teachers_turn_away_from_the_nearer_side() {
        for teacher in [oa as fn([f32; 8]) -> WheelSpeeds, smooth] {
            let mut d = [0.0; 8];
            d[FRONT_LEFT] = 230.0;
            let s = teacher(d);
            assert!(s.left > s.right, "obstacle ahead-left: turn right {s:?}");
            let mut d = [0.0; 8];
            d[RIGHT] = 230.0;
            let s = teacher(d);
            assert!(s.right > s.left, "obstacle right: turn left {s:?}");
        }
    }

    #[test]
    fn oa_keeps_its_front_turn_while_blocked() {
        let mut t = BraitenbergAvoidance::default();
        let mut d = [0.0; 8];
        d[FRONT] = 220.0;
        d[FRONT_RIGHT] = 200.0;
        let first = t.control(&obs(d, [0.0; 8])).unwrap();
        assert!(first.right > first.left, "obstacle front-right: turn left {first:?}");
        // The right side clears, the left side now reads higher: the turn must not flip.
        d[FRONT_RIGHT] = 0.0;
        d[LEFT] = 200.0;
        let second = t.control(&obs(d, [0.0; 8])).unwrap();
        assert_eq!(second.left > second.right, first.left > first.right);
        t.reset();
        assert_eq!(t.front_turn, None);
    }

    #[test]
    fn oa_never_freezes_where_the_pushes_balance() {
        // A reading where braking and turning cancelled in an earlier version (recorded in a corridor).
        let s = oa([176.0, 211.0, 0.0, 97.0, 117.0, 195.0, 184.0, 187.0]);
        assert!((s.right - s.left).abs() >= 100.0, "must turn decisively: {s:?}");
        // Symmetric walls ahead-left and ahead-right that stop forward motion: it still turns.
        let mut d = [0.0; 8];
        d[FRONT_LEFT] = 223.0;
        d[FRONT_RIGHT] = 223.0;
        let s = oa(d);
        assert!((s.left + s.right).abs() < 120.0 && (s.right - s.left).abs() >= 100.0, "{s:?}");
    }

    #[test]
    fn oa_speeds_are_limited() {
        for v in [0.0, 100.0, 200.0, 255.0, 1e6] {
            for i in 0..8 {
                let mut d = [0.0; 8];
                d[i] = v;
                let s = oa(d);
                assert!(s.left.abs() <= 300.0 && s.right.abs() <= 300.0);
            }
        }
    }

    #[test]
    fn teachers_reject_non_finite_input() {
        let mut d = [0.0; 8];
        d[3] = f32::NAN;
        assert!(BraitenbergAvoidance::default().control(&obs(d, [0.0; 8])).is_err());
        let mut c = [0.0; 8];
        c[5] = f32::INFINITY;
        assert!(RedSeeker::default().control(&obs([0.0; 8], c)).is_err());
    }

    fn smooth(distances: [f32; 8]) -> WheelSpeeds {
        SmoothAvoidance::default().control(&obs(distances, [0.0; 8])).unwrap()
    }

    #[test]
    fn smooth_oa_cruises_and_backs_away() {
        let s = smooth([0.0; 8]);
        assert!((s.left - s.right).abs() < 3.0 && s.left > 190.0, "nearly straight at the soft cruise: {s:?}");
        let mut d = [0.0; 8];
        d[FRONT] = 255.0;
        let s = smooth(d);
        assert!(s.left + s.right < 0.0 && s.left > s.right, "reverses turning clockwise: {s:?}");
        d[REAR] = 255.0;
        let s = smooth(d);
        assert!(s.left + s.right >= 0.0 && s.left - s.right > 100.0, "turns in place, not into the rear: {s:?}");
    }

    #[test]
    fn smooth_oa_is_memoryless_and_smooth() {
        let mut t = SmoothAvoidance::default();
        let d = [220.0, 200.0, 0.0, 97.0, 117.0, 195.0, 184.0, 187.0];
        let first = t.control(&obs(d, [0.0; 8])).unwrap();
        t.control(&obs([255.0; 8], [0.0; 8])).unwrap();
        assert_eq!(t.control(&obs(d, [0.0; 8])).unwrap(), first, "the same readings, the same command");
        // One raw unit on any sensor moves a wheel by at most a few steps/s.
        for i in 0..8 {
            let mut e = d;
            e[i] += 1.0;
            let s = t.control(&obs(e, [0.0; 8])).unwrap();
            assert!((s.left - first.left).abs() < 8.0 && (s.right - first.right).abs() < 8.0, "sensor {i}: {s:?}");
        }
        let mut bad = d;
        bad[2] = f32::NAN;
        assert!(t.control(&obs(bad, [0.0; 8])).is_err());
    }

    #[test]
    fn smooth_oa_never_stands_still() {
        // Every combination of five readings per sensor: some wheel always turns at ≥ 50 steps/s,
        // so a dead end, a corner or balanced pushes leave the teacher no standstill to settle in.
        let slowest = slowest_command(&[0.0, 150.0, 175.0, 215.0, 255.0], smooth);
        assert!(slowest >= 50.0, "slowest command {slowest} steps/s");
    }

    #[test]
    fn gs_rotates_in_place_without_red() {
        let s = gs([0.0; 8]);
        assert_eq!(s.left, -s.right);
        assert!(s.left > 0.0, "first search turns right");
    }

    #[test]
    fn gs_drives_straight_at_centred_red() {
        let s = gs([0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(s, WheelSpeeds::new(250.0, 250.0));
    }

    #[test]
    fn gs_turns_towards_red_and_remembers_the_side() {
        let mut t = RedSeeker::default();
        let s = t.control(&obs([0.0; 8], [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])).unwrap();
        assert!(s.right > s.left, "red on the left: turn left {s:?}");
        let search = t.control(&obs([0.0; 8], [0.0; 8])).unwrap();
        assert!(search.right > 0.0 && search.left < 0.0, "search towards the left {search:?}");
    }

    #[test]
    fn gs_stops_when_red_fills_enough_blocks() {
        assert_eq!(gs([0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0]), WheelSpeeds::STOP);
        assert_ne!(gs([0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]), WheelSpeeds::STOP);
    }
}
