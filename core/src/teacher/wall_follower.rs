//! [`WallFollower`]: a memoryless OA teacher that explores by following walls on its left.
//!
//! It reacts late (proximity ½ at ≈ 13 cm from the body surface) and steers to hold a wall on its
//! left at ≈ 10 cm, so it runs along borders and through the gaps beside obstacles instead of
//! orbiting the middle of a room. In front of a wall, in a corner or when nearly stopped it turns
//! clockwise, which keeps the wall on its left and gives the same readings the same command.

use super::{logistic, soft_limited, FRONT, FRONT_LEFT, FRONT_RIGHT, LEFT, REAR, REAR_LEFT, REAR_RIGHT, RIGHT};
use crate::controller::{ControlError, Controller, Observation, WheelSpeeds};
use crate::normalise::MAX_WHEEL_SPEED;

/// Parameters of [`WallFollower`]. Speeds in steps/s; sensor values on the raw 0..255 scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallFollowerParams {
    /// Forward speed with nothing near, before the soft limit.
    pub cruise: f32,
    /// Raw value at which a sensor's proximity is ½: `p = 1 / (1 + exp(−(raw − centre) / width))`.
    /// The default 220 is ≈ 13 cm from the body surface with the paper's linear 4–80 cm sensors.
    pub proximity_centre: f32,
    /// Raw units per e-fold of the proximity's logistic.
    pub proximity_width: f32,
    /// Forward speed removed per unit of front proximity (more than `cruise`: it backs away).
    pub brake_front: f32,
    /// Forward speed removed per unit of front-left plus front-right proximity.
    pub brake_diagonal: f32,
    /// Forward speed removed per unit of front-left *times* front-right proximity (a narrow gap).
    pub brake_squeeze: f32,
    /// Forward speed added per unit of rear proximity (half that for each rear diagonal).
    pub push_rear: f32,
    /// Turn (half the wheel-speed difference) per unit of front-right − front-left proximity.
    pub turn_diagonal: f32,
    /// Counter-clockwise turn per unit of right proximity (the left side is the followed wall).
    pub turn_right_side: f32,
    /// Clockwise turn per unit of front proximity.
    pub turn_front: f32,
    /// Clockwise turn when nearly stopped: `escape_turn · logistic((escape_speed − |forward|) /
    /// escape_width)`.
    pub escape_turn: f32,
    /// Forward speed (either sign) at which the escape turn is half on.
    pub escape_speed: f32,
    /// Speed units per e-fold of the escape's logistic.
    pub escape_width: f32,
    /// Turn per unit of `(follow_set − left) / 255`, gated on a wall being on the left.
    pub follow_gain: f32,
    /// Raw left reading the follower holds (the default 235 is ≈ 10 cm from the body surface).
    pub follow_set: f32,
    /// Raw left reading at which the follow term is half on (the default 205 is ≈ 19 cm): a wall
    /// farther away is not followed, so in an open room the robot drives straight.
    pub follow_gate: f32,
    /// Raw units per e-fold of the gate's logistic.
    pub follow_gate_width: f32,
    /// Each wheel is limited softly, `max_speed · tanh(v / max_speed)` (≤ [`MAX_WHEEL_SPEED`]).
    pub max_speed: f32,
}

impl WallFollowerParams {
    /// The defaults: collision- and stall-free as a teacher in every built-in arena.
    pub const DEFAULT: Self = Self {
        cruise: 250.0,
        proximity_centre: 220.0,
        proximity_width: 12.0,
        brake_front: 450.0,
        brake_diagonal: 100.0,
        brake_squeeze: 300.0,
        push_rear: 200.0,
        turn_diagonal: 220.0,
        turn_right_side: 90.0,
        turn_front: 150.0,
        escape_turn: 350.0,
        escape_speed: 60.0,
        escape_width: 20.0,
        follow_gain: 300.0,
        follow_set: 235.0,
        follow_gate: 205.0,
        follow_gate_width: 8.0,
        max_speed: MAX_WHEEL_SPEED,
    };

    /// [`DEFAULT`](Self::DEFAULT), but a wall is followed from ≈ 23 cm (raw 190) instead of
    /// ≈ 19 cm, for sensors that see a wall ahead earlier than the paper's single ray (a forward
    /// strip). They turn the robot away sooner and leave it beside the wall ≈ 15 cm off, where
    /// the default gate is only partly open and a switch teacher's search turn pulls the robot
    /// off the wall before its corner, into a loop in the open (`docs/oa-teacher.md`).
    pub const WIDE_FOLLOW_GATE: Self = Self { follow_gate: 190.0, ..Self::DEFAULT };
}

impl Default for WallFollowerParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A memoryless, smooth OA teacher that follows walls on its left and explores.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallFollower {
    /// The parameters.
    pub params: WallFollowerParams,
}

impl WallFollower {
    /// A teacher with the given parameters.
    pub const fn new(params: WallFollowerParams) -> Self {
        Self { params }
    }

    /// The speeds for raw distance values (0..255).
    fn speeds(&self, raw: &[f32; 8]) -> WheelSpeeds {
        let q = &self.params;
        let width = q.proximity_width.max(f32::MIN_POSITIVE);
        let p = raw.map(|r| logistic((r - q.proximity_centre) / width));
        let forward = q.cruise
            - q.brake_front * p[FRONT]
            - q.brake_diagonal * (p[FRONT_LEFT] + p[FRONT_RIGHT])
            - q.brake_squeeze * p[FRONT_LEFT] * p[FRONT_RIGHT]
            + q.push_rear * (p[REAR] + 0.5 * (p[REAR_LEFT] + p[REAR_RIGHT]));
        // Positive = counter-clockwise (left).
        let side_turn = q.turn_diagonal * (p[FRONT_RIGHT] - p[FRONT_LEFT]) + q.turn_right_side * p[RIGHT];
        let gate = logistic((raw[LEFT] - q.follow_gate) / q.follow_gate_width.max(f32::MIN_POSITIVE));
        let follow = q.follow_gain * gate * (q.follow_set - raw[LEFT]) / 255.0;
        let slow = logistic((q.escape_speed - forward.abs()) / q.escape_width.max(f32::MIN_POSITIVE));
        let turn = side_turn + follow - q.turn_front * p[FRONT] - q.escape_turn * slow;
        soft_limited(forward, turn, q.max_speed)
    }
}

impl Controller for WallFollower {
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        observation.check_distances()?;
        Ok(self.speeds(&observation.distances))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wall(distances: [f32; 8]) -> WheelSpeeds {
        WallFollower::default().control(&Observation { distances, camera: [0.0; 8] }).unwrap()
    }

    fn turn(s: WheelSpeeds) -> f32 {
        (s.right - s.left) / 2.0
    }

    #[test]
    fn cruises_straight_in_the_open_and_backs_away_from_a_wall() {
        let s = wall([0.0; 8]);
        assert!(turn(s).abs() < 1.0 && s.left > 190.0, "{s:?}");
        // A wall 25 cm to the left is too far to follow.
        let mut d = [0.0; 8];
        d[LEFT] = 170.0;
        assert!(turn(wall(d)).abs() < 5.0, "{:?}", wall(d));
        let mut d = [0.0; 8];
        d[FRONT] = 255.0;
        let s = wall(d);
        assert!(s.left + s.right < 0.0 && turn(s) < 0.0, "reverses turning clockwise: {s:?}");
        d[REAR] = 255.0;
        let s = wall(d);
        assert!(s.left + s.right >= 0.0 && turn(s) < -100.0, "turns in place, not into the rear: {s:?}");
    }

    #[test]
    fn holds_a_wall_on_its_left() {
        let mut d = [0.0; 8];
        d[LEFT] = 215.0; // ≈ 16 cm: too far, steer towards it
        assert!(turn(wall(d)) > 5.0, "{:?}", wall(d));
        d[LEFT] = 250.0; // ≈ 5 cm: too close, steer away
        assert!(turn(wall(d)) < -3.0, "{:?}", wall(d));
        let mut d = [0.0; 8];
        d[RIGHT] = 240.0;
        assert!(turn(wall(d)) > 30.0, "a near right side pushes it left: {:?}", wall(d));
        let mut d = [0.0; 8];
        d[FRONT_LEFT] = 240.0;
        assert!(turn(wall(d)) < -50.0, "an obstacle ahead-left turns it right: {:?}", wall(d));
    }

    #[test]
    fn the_wide_gate_follows_a_wall_from_farther_off() {
        let turn_with = |params, left: f32| {
            let mut distances = [0.0; 8];
            distances[LEFT] = left;
            turn(WallFollower::new(params).control(&Observation { distances, camera: [0.0; 8] }).unwrap())
        };
        let (default, wide) = (WallFollowerParams::DEFAULT, WallFollowerParams::WIDE_FOLLOW_GATE);
        // ≈ 21 cm: the default barely steers towards the wall, the wide gate does.
        assert!(turn_with(wide, 197.0) > 2.0 * turn_with(default, 197.0), "{}", turn_with(wide, 197.0));
        // ≈ 10 cm (held) and in the open, both agree.
        for left in [0.0, 235.0] {
            assert!((turn_with(wide, left) - turn_with(default, left)).abs() < 0.5, "left {left}");
        }
    }

    #[test]
    fn is_memoryless_and_smooth() {
        let mut t = WallFollower::default();
        let d = [220.0, 200.0, 230.0, 97.0, 117.0, 195.0, 184.0, 187.0];
        let o = |distances| Observation { distances, camera: [0.0; 8] };
        let first = t.control(&o(d)).unwrap();
        t.control(&o([255.0; 8])).unwrap();
        assert_eq!(t.control(&o(d)).unwrap(), first, "the same readings, the same command");
        for i in 0..8 {
            let mut e = d;
            e[i] += 1.0;
            let s = t.control(&o(e)).unwrap();
            assert!((s.left - first.left).abs() < 15.0 && (s.right - first.right).abs() < 15.0, "sensor {i}: {s:?}");
        }
        let mut bad = d;
        bad[6] = f32::NAN;
        assert!(t.control(&o(bad)).is_err());
    }

    #[test]
    fn never_stands_still() {
        // Every combination of five readings per sensor: some wheel always turns, so no dead end,
        // corner or balance of pushes is a standstill (the slowest command turns a wheel at ≈ 44).
        let slowest = super::super::slowest_command(&[0.0, 180.0, 215.0, 235.0, 255.0], wall);
        assert!(slowest >= 40.0, "slowest command {slowest} steps/s");
    }
}
