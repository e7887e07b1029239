//! The e-puck's body and differential drive: dimensions, speed limit, exact arc integration.
//!
//! A wheel speed of `s` steps/s turns the wheel at `2π·s / steps_per_revolution` rad/s; with wheel
//! radius `r` and axle `L`, the body moves at `v = r(ωL + ωR)/2` and turns at `ω = r(ωR − ωL)/L`.
//! Constant wheel speeds over a control step trace an exact circular arc (or a straight line), which
//! [`integrate`] computes in closed form — no sub-stepping error.

use std::f64::consts::TAU;

use modrc_core::WheelSpeeds;

use crate::geometry::{wrap_angle, Vec2};

/// Where the robot is: centre in metres, heading in radians (0 = +x, counter-clockwise).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Centre, metres.
    pub position: Vec2,
    /// Heading, radians in (−π, π].
    pub heading: f64,
}

impl Pose {
    /// A pose from coordinates (metres) and a heading (radians).
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Self { position: Vec2::new(x, y), heading: wrap_angle(heading) }
    }
}

/// The robot's physical constants (defaults: e-puck, see `EPUCK-FACTS.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotSpec {
    /// Collision radius of the body, metres.
    pub body_radius: f64,
    /// Wheel radius, metres.
    pub wheel_radius: f64,
    /// Distance between the wheels, metres.
    pub axle: f64,
    /// Motor steps per wheel revolution.
    pub steps_per_revolution: f64,
    /// Commanded speeds are limited to ±this, steps/s.
    pub max_speed: f64,
    /// Control step, seconds (sensors read at its start, speeds held constant over it).
    pub control_step: f64,
}

impl RobotSpec {
    /// The e-puck with the paper's speed limit of 300 steps/s and Webots' 64 ms step.
    pub const EPUCK: Self = Self {
        body_radius: 0.037,
        wheel_radius: 0.0205,
        axle: 0.052,
        steps_per_revolution: 1000.0,
        max_speed: 300.0,
        control_step: 0.064,
    };

    /// Forward speed (m/s) and turn rate (rad/s) for wheel speeds in steps/s (not limited here).
    pub fn body_velocity(&self, left: f64, right: f64) -> (f64, f64) {
        let to_rad = TAU / self.steps_per_revolution;
        let (wl, wr) = (left * to_rad, right * to_rad);
        (self.wheel_radius * (wl + wr) / 2.0, self.wheel_radius * (wr - wl) / self.axle)
    }

    /// Limits commanded speeds to ±|`max_speed`|; NaN (a speed or the limit) becomes 0. Unlike
    /// `f64::clamp` it cannot panic, whatever `max_speed` holds.
    pub fn limit(&self, speeds: WheelSpeeds) -> (f64, f64) {
        let bound = self.max_speed.abs();
        let lim = |v: f32| if v.is_nan() || bound.is_nan() { 0.0 } else { f64::from(v).clamp(-bound, bound) };
        (lim(speeds.left), lim(speeds.right))
    }
}

impl Default for RobotSpec {
    fn default() -> Self {
        Self::EPUCK
    }
}

/// The pose after driving at forward speed `v` (m/s) and turn rate `omega` (rad/s) for `dt` s,
/// along the exact arc.
pub fn integrate(pose: Pose, v: f64, omega: f64, dt: f64) -> Pose {
    let theta = pose.heading;
    let dtheta = omega * dt;
    let p = pose.position;
    let position = if dtheta.abs() < 1e-12 {
        p + Vec2::from_angle(theta) * (v * dt)
    } else {
        let r = v / omega;
        let theta1 = theta + dtheta;
        Vec2::new(p.x + r * (libm::sin(theta1) - libm::sin(theta)), p.y - r * (libm::cos(theta1) - libm::cos(theta)))
    };
    Pose { position, heading: wrap_angle(theta + dtheta) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_speed_is_about_3_9_cm_per_second() {
        let (v, w) = RobotSpec::EPUCK.body_velocity(300.0, 300.0);
        assert!((v - 0.038_641_6).abs() < 1e-6, "{v}");
        assert_eq!(w, 0.0);
    }

    #[test]
    fn spinning_in_place_does_not_move_the_centre() {
        let spec = RobotSpec::EPUCK;
        let (v, w) = spec.body_velocity(-100.0, 100.0);
        let p = integrate(Pose::new(0.3, -0.2, 1.0), v, w, 0.064);
        assert_eq!(p.position, Vec2::new(0.3, -0.2));
        assert!(p.heading > 1.0);
    }

    #[test]
    fn limits_and_nan() {
        assert_eq!(RobotSpec::EPUCK.limit(WheelSpeeds::new(f32::NAN, -1e9)), (0.0, -300.0));
    }

    #[test]
    fn a_negative_or_nan_limit_does_not_panic() {
        let negative = RobotSpec { max_speed: -100.0, ..RobotSpec::EPUCK };
        assert_eq!(negative.limit(WheelSpeeds::new(250.0, -250.0)), (100.0, -100.0));
        let nan = RobotSpec { max_speed: f64::NAN, ..RobotSpec::EPUCK };
        assert_eq!(nan.limit(WheelSpeeds::new(250.0, -3.0)), (0.0, 0.0));
    }
}
