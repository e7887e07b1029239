//! §V baseline: Arkin's vector method with equal gains — the average of two behaviours' wheel speeds.
//!
//! `[vL, vR] = ½ ([vL, vR]_A + [vL, vR]_B)`. The paper combines the OA and GS behaviours this way
//! (over the teachers or over trained modules) and shows its weakness: when the goal lies among
//! obstacles the two commands cancel and the robot stops (Fig. 10b). Both behaviours are stepped
//! every control step, so each keeps its own memory current.

use crate::controller::{ControlError, Controller, Observation, WheelSpeeds};

/// Equal-gain combination of two controllers: each wheel gets the mean of the two commands.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VectorMethod<A, B> {
    /// The first behaviour (obstacle avoidance in the paper).
    pub a: A,
    /// The second behaviour (goal seeking in the paper).
    pub b: B,
}

impl<A, B> VectorMethod<A, B> {
    /// Combines `a` and `b`.
    pub const fn new(a: A, b: B) -> Self {
        Self { a, b }
    }
}

impl<A: Controller, B: Controller> Controller for VectorMethod<A, B> {
    /// Steps both behaviours. A non-finite sense is rejected before either steps
    /// ([`Observation::check`]), so both keep their state and stay in step with each other.
    fn control(&mut self, observation: &Observation) -> Result<WheelSpeeds, ControlError> {
        observation.check()?;
        let a = self.a.control(observation);
        let b = self.b.control(observation);
        let (a, b) = (a?, b?);
        Ok(WheelSpeeds::new(0.5 * (a.left + b.left), 0.5 * (a.right + b.right)))
    }

    fn reset(&mut self) {
        self.a.reset();
        self.b.reset();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teacher::{BraitenbergAvoidance, RedSeeker};

    struct Fixed(WheelSpeeds);
    impl Controller for Fixed {
        fn control(&mut self, _: &Observation) -> Result<WheelSpeeds, ControlError> {
            Ok(self.0)
        }
    }

    const OBS: Observation = Observation { distances: [0.0; 8], camera: [0.0; 8] };

    #[test]
    fn averages_each_wheel() {
        let mut v = VectorMethod::new(Fixed(WheelSpeeds::new(100.0, -50.0)), Fixed(WheelSpeeds::new(300.0, 250.0)));
        assert_eq!(v.control(&OBS).unwrap(), WheelSpeeds::new(200.0, 100.0));
    }

    #[test]
    fn opposite_commands_cancel() {
        let mut v = VectorMethod::new(Fixed(WheelSpeeds::new(-200.0, -200.0)), Fixed(WheelSpeeds::new(200.0, 200.0)));
        assert_eq!(v.control(&OBS).unwrap(), WheelSpeeds::STOP);
    }

    #[test]
    fn combines_the_teachers_and_propagates_errors() {
        let mut v = VectorMethod::new(BraitenbergAvoidance::default(), RedSeeker::default());
        let s = v.control(&OBS).unwrap();
        // OA cruises at 250, GS searches clockwise at ±150.
        assert_eq!(s, WheelSpeeds::new(200.0, 50.0));
        let mut bad = OBS;
        bad.distances[0] = f32::NAN;
        assert!(v.control(&bad).is_err());
    }

    #[test]
    fn a_non_finite_sense_leaves_both_behaviours_as_they_were() {
        use crate::normalise::InputError;
        let mut v = VectorMethod::new(BraitenbergAvoidance::default(), RedSeeker::default());
        let before = v;
        let mut bad = OBS;
        bad.distances[0] = 250.0; // an obstacle ahead: the avoidance would choose a turn and keep it
        bad.camera[2] = f32::NAN;
        assert_eq!(v.control(&bad), Err(ControlError::Input(InputError::NonFinite { channel: 10 })));
        assert_eq!(v, before, "neither behaviour stepped");
    }
}
