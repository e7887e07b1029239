//! The S&CM's own teacher: switch to goal seeking while red is in view and the way ahead is clear.

use crate::controller::{ControlError, Controller, Observation, WheelSpeeds};
use crate::normalise::MAX_WHEEL_SPEED;

use super::{logistic, FRONT, FRONT_LEFT, FRONT_RIGHT, LEFT};

/// Parameters of [`RedSwitch`]. Sensor values on the raw 0..255 scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RedSwitchParams {
    /// Reading of the nearest of the three front sensors at which half of the command goes back
    /// to avoidance (240 ≈ 8 cm from the body with the paper's 4–80 cm sensors).
    pub danger_centre: f32,
    /// Width of that logistic hand-over, raw units.
    pub danger_width: f32,
    /// Share of the command given to goal seeking while no red is in view (along a wall on the
    /// left; [`Self::search_open`] of it in the open): its search turn mixed into avoidance, so
    /// that the camera sweeps the room ("OA + the searching turn of GS").
    pub search_share: f32,
    /// Fraction of [`Self::search_share`] kept in the open, away from a wall on the left (0..1;
    /// 1 = the same share everywhere). A weak search turn in the open lets the robot cross a room
    /// between walls instead of circling in it; along a wall the full share sweeps the camera.
    pub search_open: f32,
    /// Raw left reading at which the search share is half way from open to along a wall (205 ≈
    /// 19 cm, where [`super::WallFollower`] starts to follow a wall).
    pub search_wall_centre: f32,
    /// Raw units per e-fold of that logistic.
    pub search_wall_width: f32,
    /// Clockwise turn (half the wheel-speed difference) added where the two fight to a standstill:
    /// red in view, the hand-over half way and the blended command nearly stopped. Without it the
    /// blend of two controllers that never stand still can: goal seeking pulls towards red behind
    /// a corner as hard as avoidance pushes back. Clockwise, as [`super::WallFollower`] turns.
    pub escape_turn: f32,
    /// Blended forward speed (either sign) at which the escape turn is half on.
    pub escape_speed: f32,
    /// Speed units per e-fold of the escape's logistic.
    pub escape_width: f32,
}

impl RedSwitchParams {
    /// The defaults measured in `docs/oa-teacher.md`.
    pub const DEFAULT: Self = Self {
        danger_centre: 240.0,
        danger_width: 6.0,
        search_share: 0.1,
        search_open: 1.0,
        search_wall_centre: 205.0,
        search_wall_width: 8.0,
        escape_turn: 250.0,
        escape_speed: 60.0,
        escape_width: 20.0,
    };

    /// A search turn strong along a wall (0.2) and weak in the open (0.06), for sensors that see
    /// a wide lobe: the robot crosses an open room between walls instead of circling in it, and
    /// sweeps the camera along the walls (measured in `docs/oa-teacher.md`).
    pub const WALL_GATED_SEARCH: Self = Self { search_share: 0.2, search_open: 0.3, ..Self::DEFAULT };
}

impl Default for RedSwitchParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Blends an avoidance and a goal-seeking controller: goal seeking while any camera block is red
/// and nothing is close ahead, avoidance otherwise, and [`RedSwitchParams::search_share`] of goal
/// seeking while no red is in view (less in the open, [`RedSwitchParams::search_open`]). Where
/// the blend would stand still with red in view (goal seeking towards red behind a corner,
/// avoidance backing away from it) it turns clockwise by [`RedSwitchParams::escape_turn`], so the
/// robot turns away and avoidance leads it round. Both controllers are stepped every control
/// step, so each keeps its own memory current.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RedSwitch<A, G> {
    /// Obstacle avoidance.
    pub avoid: A,
    /// Goal seeking.
    pub seek: G,
    /// The parameters.
    pub params: RedSwitchParams,
}

impl<A, G> RedSwitch<A, G> {
    /// Switches between `avoid` and `seek` with `params`.
    pub const fn new(avoid: A, seek: G, params: RedSwitchParams) -> Self {
        Self { avoid, seek, params }
    }

    /// The share of goal seeking in the command for these senses (0..1).
    pub fn seek_share(&self, observation: &Observation) -> f32 {
        self.share_in(self.situation(observation))
    }

    /// What the switch reads from the senses.
    fn situation(&self, observation: &Observation) -> Situation {
        let q = self.params;
        let d = &observation.distances;
        let nearest_ahead = d[FRONT].max(d[FRONT_LEFT]).max(d[FRONT_RIGHT]);
        Situation {
            clear: 1.0 - logistic((nearest_ahead - q.danger_centre) / q.danger_width.max(f32::MIN_POSITIVE)),
            red: observation.camera.iter().any(|&c| c > 0.5),
            along_wall: logistic((d[LEFT] - q.search_wall_centre) / q.search_wall_width.max(f32::MIN_POSITIVE)),
        }
    }

    /// The share of goal seeking in situation `s` (0..1).
    fn share_in(&self, s: Situation) -> f32 {
        let q = self.params;
        let share = unit(q.search_share) * (unit(q.search_open) + (1.0 - unit(q.search_open)) * s.along_wall);
        s.clear * if s.red { 1.0 } else { share }
    }

    /// The clockwise escape turn for the blended `forward` speed: full where red is in view, the
    /// hand-over is half way (`4·clear·(1 − clear)` = 1) and the blend stands still.
    fn escape_in(&self, s: Situation, forward: f32) -> f32 {
        if !s.red {
            return 0.0;
        }
        let q = self.params;
        let slow = logistic((q.escape_speed - forward.abs()) / q.escape_width.max(f32::MIN_POSITIVE));
        q.escape_turn * 4.0 * s.clear * (1.0 - s.clear) * slow
    }
}

/// `x` clamped to 0..1; NaN counts as 0 (`clamp` would keep the NaN).
fn unit(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0)
    }
}

/// What the switch reads from the senses, once per step.
#[derive(Clone, Copy, Debug)]
struct Situation {
    /// How clear the way ahead is (0..1): 1 − the logistic danger of the nearest front sensor.
    clear: f32,
    /// Whether any camera block sees red.
    red: bool,
    /// How surely a wall is on the left (0..1), for the search share.
    along_wall: f32,
}

impl<A: Controller, G: Controller> Controller for RedSwitch<A, G> {
    /// Steps both controllers; fails if either fails or a sense is not finite.
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        observation.check()?;
        let avoid = self.avoid.control(observation);
        let seek = self.seek.control(observation);
        let (avoid, seek) = (avoid?, seek?);
        let situation = self.situation(observation);
        let w = self.share_in(situation);
        let (left, right) = (w * seek.left + (1.0 - w) * avoid.left, w * seek.right + (1.0 - w) * avoid.right);
        let turn = self.escape_in(situation, (left + right) / 2.0);
        Ok(WheelSpeeds::new(left + turn, right - turn).limited(MAX_WHEEL_SPEED))
    }

    fn reset(&mut self) {
        self.avoid.reset();
        self.seek.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A controller that always answers `speeds` and counts its calls.
    #[derive(Default)]
    struct Fixed {
        speeds: (f32, f32),
        calls: usize,
    }

    impl Controller for Fixed {
        fn control(&mut self, _: &Observation) -> Result<WheelSpeeds, ControlError> {
            self.calls += 1;
            Ok(WheelSpeeds::new(self.speeds.0, self.speeds.1))
        }
    }

    /// The switch over two fixed commands, without its escape turn.
    fn switch() -> RedSwitch<Fixed, Fixed> {
        let avoid = Fixed { speeds: (100.0, -100.0), calls: 0 };
        let seek = Fixed { speeds: (250.0, 250.0), calls: 0 };
        RedSwitch::new(avoid, seek, RedSwitchParams { escape_turn: 0.0, ..RedSwitchParams::DEFAULT })
    }

    fn senses(front: f32, red: bool) -> Observation {
        let mut o = Observation { distances: [0.0; 8], camera: [0.0; 8] };
        o.distances[FRONT_LEFT] = front;
        o.camera[3] = if red { 1.0 } else { 0.0 };
        o
    }

    fn close(a: WheelSpeeds, b: (f32, f32)) -> bool {
        (a.left - b.0).abs() < 1.0 && (a.right - b.1).abs() < 1.0
    }

    #[test]
    fn seeks_red_when_clear_and_avoids_when_close() {
        let mut s = switch();
        assert!(close(s.control(&senses(0.0, true)).unwrap(), (250.0, 250.0)));
        let blend = |w: f32| (w * 250.0 + (1.0 - w) * 100.0, w * 250.0 - (1.0 - w) * 100.0);
        let near = s.control(&senses(255.0, true)).unwrap();
        assert!(close(near, blend(0.076)), "≈ 4 cm: mostly avoidance, {near:?}");
        let halfway = s.control(&senses(240.0, true)).unwrap();
        assert!(close(halfway, blend(0.5)), "{halfway:?}");
        assert_eq!((s.avoid.calls, s.seek.calls), (3, 3), "both are stepped every step");
    }

    #[test]
    fn mixes_in_the_search_share_without_red() {
        let mut s = switch();
        s.params = RedSwitchParams { escape_turn: 0.0, ..RedSwitchParams::WALL_GATED_SEARCH };
        let q = s.params;
        let searching = |share: f32| (100.0 + share * 150.0, -100.0 + share * 350.0);
        let open = s.control(&senses(0.0, false)).unwrap();
        assert!(close(open, searching(q.search_share * q.search_open)), "in the open: {open:?}");
        let mut along_wall = senses(0.0, false);
        along_wall.distances[LEFT] = 240.0;
        let y = s.control(&along_wall).unwrap();
        assert!(close(y, searching(q.search_share)), "a wall on the left: the full share, {y:?}");
        s.params.search_open = 1.0;
        assert!(close(s.control(&senses(0.0, false)).unwrap(), searching(q.search_share)), "the same share everywhere");
        assert_eq!(RedSwitchParams::DEFAULT.search_open, 1.0, "the default: one share everywhere");
        for share in [0.0, -1.0, f32::NAN] {
            s.params.search_share = share;
            assert!(close(s.control(&along_wall).unwrap(), (100.0, -100.0)), "share {share}: avoidance alone");
        }
    }

    #[test]
    fn turns_clockwise_where_seeking_and_avoiding_cancel() {
        // Avoidance backs away as fast as goal seeking drives on: halfway through the hand-over
        // the blend alone stands still, in front of a corner with red beyond it.
        let avoid = Fixed { speeds: (-150.0, -150.0), calls: 0 };
        let seek = Fixed { speeds: (150.0, 150.0), calls: 0 };
        let mut s = RedSwitch::new(avoid, seek, RedSwitchParams::DEFAULT);
        let y = s.control(&senses(240.0, true)).unwrap();
        assert!(y.left > 200.0 && y.right < -200.0 && (y.left + y.right).abs() < 1.0, "turns in place: {y:?}");
        let y = s.control(&senses(0.0, true)).unwrap();
        assert!(close(y, (150.0, 150.0)), "nothing ahead, no escape: {y:?}");
        let y = s.control(&senses(240.0, false)).unwrap();
        assert!((y.left - y.right).abs() < 1e-3, "no red, no conflict, no escape: {y:?}");
        // Driving on, the blend needs no escape.
        s.avoid.speeds = (150.0, 150.0);
        let y = s.control(&senses(240.0, true)).unwrap();
        assert!((y.left - y.right).abs() < 10.0, "at most a slight turn: {y:?}");
    }

    #[test]
    fn rejects_non_finite_senses() {
        let mut s = switch();
        let mut o = senses(0.0, true);
        o.camera[0] = f32::NAN;
        assert!(s.control(&o).is_err());
        let mut o = senses(0.0, true);
        o.distances[5] = f32::INFINITY;
        assert!(s.control(&o).is_err());
        assert_eq!(s.avoid.calls, 0, "nothing is stepped on bad senses");
    }
}
