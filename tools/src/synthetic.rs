//! Small synthetic demonstrations for tests and benchmarks (not the paper's data).
//!
//! [`obstacle_avoidance`] drives eight distance channels with smooth seeded random processes and
//! answers with a clamped Braitenberg rule; [`goal_seeking`] keeps a red target's bearing and
//! distance in a tiny kinematic loop, renders it into the eight camera blocks and answers with a
//! red-seeking rule (rotate while nothing is red, steer to centre it, stop when it fills the view,
//! then the target "moves" to a new bearing). Both are deterministic functions of their seed, so
//! the training pipeline can be tested and benchmarked without the simulator.

use modrc_core::rng::SplitMix64;
use rand_core::RngCore;

use crate::dataset::{Dataset, Sample};

/// Control step of the synthetic demonstrations, seconds (the e-puck's 64 ms).
pub const STEP_S: f64 = 0.064;

fn uniform(rng: &mut SplitMix64) -> f32 {
    modrc_core::rng::unit_f32(rng.next_u32())
}

/// An OA-like demonstration of `steps` rows.
pub fn obstacle_avoidance(steps: usize, seed: u64) -> Dataset {
    let mut rng = SplitMix64::new(seed);
    let mut level = [0.0f32; 8];
    let mut drift = [0.0f32; 8];
    let samples = (0..steps)
        .map(|k| {
            for (l, d) in level.iter_mut().zip(drift.iter_mut()) {
                *d = 0.9 * *d + 0.04 * (uniform(&mut rng) - 0.5);
                *l = (*l + *d).clamp(-0.3, 1.0);
            }
            let distances = level.map(|l| (l.max(0.0) * 255.0).round());
            let side = |i: usize| distances[i] / 255.0;
            // Sensor 0 forward, counter-clockwise: 1, 2 on the left, 6, 7 on the right.
            let left = 180.0 - 250.0 * side(0) + 200.0 * (side(7) + 0.5 * side(6)) - 200.0 * (side(1) + 0.5 * side(2));
            let right = 180.0 - 250.0 * side(0) + 200.0 * (side(1) + 0.5 * side(2)) - 200.0 * (side(7) + 0.5 * side(6));
            Sample {
                time_s: k as f64 * STEP_S,
                distances,
                left_steps_s: left.clamp(-300.0, 300.0).round(),
                right_steps_s: right.clamp(-300.0, 300.0).round(),
                ..Default::default()
            }
        })
        .collect();
    Dataset::new(samples)
}

/// A GS-like demonstration of `steps` rows.
pub fn goal_seeking(steps: usize, seed: u64) -> Dataset {
    let mut rng = SplitMix64::new(seed);
    let half_view = 0.87f32; // ≈ 99.5° / 2
    let mut bearing = 2.0f32;
    let mut distance = 1.0f32;
    let mut samples = Vec::with_capacity(steps);
    for k in 0..steps {
        let width = (0.08 / distance.max(0.05)).min(2.0 * half_view);
        let camera: [f32; 8] = core::array::from_fn(|b| {
            let lo = -half_view + 2.0 * half_view * b as f32 / 8.0;
            let hi = lo + 2.0 * half_view / 8.0;
            // Block 0 is on the left: bearing positive to the left.
            let (t_lo, t_hi) = (-bearing - width / 2.0, -bearing + width / 2.0);
            f32::from(u8::from(t_hi > lo && t_lo < hi))
        });
        let red: Vec<usize> = (0..8).filter(|&b| camera[b] == 1.0).collect();
        let (left, right) = if red.is_empty() {
            (-120.0, 120.0)
        } else if red.len() >= 6 {
            (0.0, 0.0)
        } else {
            let centre = red.iter().sum::<usize>() as f32 / red.len() as f32 - 3.5;
            // Centre −3.5..3.5: the outer wheel reaches the e-puck's 300 steps/s at the edge.
            (160.0 + 40.0 * centre, 160.0 - 40.0 * centre)
        };
        let mut event = String::new();
        // Kinematics: turning changes the bearing, driving forward closes the distance.
        bearing = bearing - (right - left) * 0.0009 + 0.01 * (uniform(&mut rng) - 0.5);
        bearing = (bearing + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
        distance -= (left + right) * 0.5 * 0.000_13 * libm::cosf(bearing).max(0.0);
        if red.len() >= 6 {
            distance = 0.6 + uniform(&mut rng);
            bearing = std::f32::consts::PI * (2.0 * uniform(&mut rng) - 1.0);
            event = "catch:red".into();
        }
        samples.push(Sample {
            time_s: k as f64 * STEP_S,
            camera,
            left_steps_s: left,
            right_steps_s: right,
            event,
            ..Default::default()
        });
    }
    Dataset::new(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_and_varied() {
        assert_eq!(obstacle_avoidance(300, 4), obstacle_avoidance(300, 4));
        assert_ne!(obstacle_avoidance(300, 4), obstacle_avoidance(300, 5));
        let gs = goal_seeking(3000, 1);
        let seen = gs.samples.iter().filter(|s| s.camera.contains(&1.0)).count();
        let caught = gs.samples.iter().filter(|s| !s.event.is_empty()).count();
        assert!(seen > 300 && seen < 2900, "{seen}");
        assert!(caught >= 3, "{caught}");
        let oa = obstacle_avoidance(3000, 1);
        assert!(oa.samples.iter().any(|s| s.distances.iter().any(|&d| d > 100.0)));
        assert!(oa.samples.iter().any(|s| s.left_steps_s != s.right_steps_s));
    }

    #[test]
    fn wheel_speeds_stay_within_what_a_dataset_file_may_hold() {
        let max = modrc_core::normalise::MAX_WHEEL_SPEED;
        for data in [obstacle_avoidance(3000, 1), goal_seeking(3000, 1), goal_seeking(3000, 2)] {
            for s in &data.samples {
                assert!(s.left_steps_s.abs() <= max && s.right_steps_s.abs() <= max, "{s:?}");
            }
        }
    }
}
