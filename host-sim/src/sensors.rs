//! The robot's senses: the paper's 8 long-range distance sensors and the 120-column camera.
//!
//! **Distance sensors.** One sensor every 45°, sensor 0 facing forward, counter-clockwise, each on
//! the body surface (body radius from the centre). A ray's distance `d` is measured from there:
//! value = 255 for `d ≤ 0.04 m`, falling linearly to 0 at `d ≥ 0.80 m` (`255 · (0.80 − d) / 0.76`).
//! The paper models each sensor as a **single ray** ([`DistanceSensorSpec::PAPER`], the default).
//! A single ray makes a reading jump (e.g. 230 ↔ 5) whenever it grazes an edge, so a reading is
//! not continuous in the pose, and a memoryless controller can lock into a step-to-step flicker
//! there. [`DistanceSensorSpec::CONE`] is a narrow beam instead, as on the real robot:
//! [`DistanceSensorSpec::rays`] rays fanned evenly over ±[`DistanceSensorSpec::cone_half_angle`]
//! from the sensor, the value the mean of their values, so an edge entering the beam moves the
//! reading in steps of 1/7. Noise, if enabled, is seeded Gaussian added to that value before
//! clamping to 0..255.
//!
//! **Camera.** A pinhole camera with a 99.5° horizontal field of view [`CameraSpec::offset`] ahead
//! of the centre, rendering 120 columns (one ray per column through the column's centre on the
//! image plane, column 0 on the left) by a 1D depth buffer: every segment and circle is projected
//! onto the columns it covers and the nearest surface wins. All 4 rows of a column get its colour
//! (the world is 2D). The §III preprocessing of `modrc_core::camera` then gives the 8 blocks.

use modrc_core::camera::{CameraImage, CAMERA_COLUMNS};

use crate::geometry::Vec2;
use crate::robot::Pose;
use crate::world::{World, BACKGROUND_COLOUR};

/// Geometry and response of the long-range distance sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceSensorSpec {
    /// Distance (m, from the body surface) at and below which a ray reads 255.
    pub min_range: f64,
    /// Distance (m, from the body surface) at and beyond which a ray reads 0.
    pub max_range: f64,
    /// Standard deviation of additive Gaussian noise, raw units (0 = noise-free, the paper's model).
    pub noise_std: f64,
    /// Rays per sensor (1 = the paper's single ray).
    pub rays: usize,
    /// Half the beam's opening angle, radians (the outer rays' bearing from the sensor's axis).
    pub cone_half_angle: f64,
}

impl DistanceSensorSpec {
    /// The paper's sensors: 4–80 cm, single rays, no noise.
    pub const PAPER: Self = Self { min_range: 0.04, max_range: 0.80, noise_std: 0.0, rays: 1, cone_half_angle: 0.0 };

    /// The paper's range and response with each sensor a beam of 7 rays over ±10°.
    pub const CONE: Self = Self { rays: 7, cone_half_angle: 10.0 * std::f64::consts::PI / 180.0, ..Self::PAPER };

    /// The noise-free value (0..255) of one ray whose surface is `d` metres from the body surface
    /// (`None` = nothing within range).
    pub fn value(&self, d: Option<f64>) -> f64 {
        match d {
            None => 0.0,
            Some(d) if d <= self.min_range => 255.0,
            Some(d) if d >= self.max_range => 0.0,
            Some(d) => 255.0 * (self.max_range - d) / (self.max_range - self.min_range),
        }
    }

    /// Bearing of ray `j` (of [`Self::rays`]) from its sensor's axis, radians.
    pub fn ray_offset(&self, j: usize) -> f64 {
        if self.rays <= 1 {
            return 0.0;
        }
        self.cone_half_angle * (2.0 * j as f64 / (self.rays - 1) as f64 - 1.0)
    }

    /// The noise-free values (0..255) of the 8 sensors, each the mean over its rays.
    pub fn values(&self, world: &World, pose: Pose, body_radius: f64) -> [f64; SENSOR_COUNT] {
        let rays = self.rays.max(1);
        let forward = Vec2::from_angle(pose.heading);
        let mut out = [0.0; SENSOR_COUNT];
        for (i, v) in out.iter_mut().enumerate() {
            let axis = to_world(SENSOR_DIRECTIONS[i], forward);
            let origin = pose.position + axis * body_radius;
            let sum: f64 = (0..rays)
                .map(|j| {
                    self.value(world.cast(origin, axis.rotated(self.ray_offset(j)), self.max_range).map(|h| h.distance))
                })
                .sum();
            *v = sum / rays as f64;
        }
        out
    }
}

impl Default for DistanceSensorSpec {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Number of distance sensors.
pub const SENSOR_COUNT: usize = 8;

/// Bearing of sensor `i` relative to the heading, radians (`i · 45°`).
pub fn sensor_bearing(i: usize) -> f64 {
    i as f64 * std::f64::consts::FRAC_PI_4
}

const D: f64 = std::f64::consts::FRAC_1_SQRT_2;
/// Unit directions of the sensors in the robot frame (x forward, y left).
const SENSOR_DIRECTIONS: [Vec2; SENSOR_COUNT] = [
    Vec2::new(1.0, 0.0),
    Vec2::new(D, D),
    Vec2::new(0.0, 1.0),
    Vec2::new(-D, D),
    Vec2::new(-1.0, 0.0),
    Vec2::new(-D, -D),
    Vec2::new(0.0, -1.0),
    Vec2::new(D, -D),
];

/// `v` (robot frame) in the world frame of a robot whose heading is the unit vector `forward`.
fn to_world(v: Vec2, forward: Vec2) -> Vec2 {
    Vec2::new(forward.x * v.x - forward.y * v.y, forward.y * v.x + forward.x * v.y)
}

/// The camera's optics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    /// Horizontal field of view, radians.
    pub field_of_view: f64,
    /// Distance of the pinhole ahead of the body centre, metres.
    pub offset: f64,
}

impl CameraSpec {
    /// The paper's e-puck camera: 99.5°, pinhole 3 cm ahead of the centre.
    pub const PAPER: Self = Self { field_of_view: 99.5 * std::f64::consts::PI / 180.0, offset: 0.03 };

    /// `tan` of the bearing of column `c`'s centre (positive = left).
    pub fn column_slope(&self, c: usize) -> f64 {
        let half = libm::tan(self.field_of_view / 2.0);
        half * (1.0 - 2.0 * (c as f64 + 0.5) / CAMERA_COLUMNS as f64)
    }

    /// Bearing of column `c`'s centre relative to the heading, radians (positive = left).
    pub fn column_bearing(&self, c: usize) -> f64 {
        libm::atan(self.column_slope(c))
    }
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self::PAPER
    }
}

/// Reusable buffers for rendering (so a step does not allocate).
#[derive(Clone, Debug)]
pub struct CameraRenderer {
    spec: CameraSpec,
    half_tan: f64,
    slopes: [f64; CAMERA_COLUMNS],
    depth: [f64; CAMERA_COLUMNS],
    colour: [[u8; 3]; CAMERA_COLUMNS],
}

/// Nearest depth a surface may have to be drawn, metres along the optical axis.
const NEAR: f64 = 1e-4;

impl CameraRenderer {
    /// A renderer for `spec`.
    pub fn new(spec: CameraSpec) -> Self {
        let mut slopes = [0.0; CAMERA_COLUMNS];
        for (c, s) in slopes.iter_mut().enumerate() {
            *s = spec.column_slope(c);
        }
        Self {
            spec,
            half_tan: libm::tan(spec.field_of_view / 2.0),
            slopes,
            depth: [f64::INFINITY; CAMERA_COLUMNS],
            colour: [BACKGROUND_COLOUR; CAMERA_COLUMNS],
        }
    }

    /// The optics.
    pub fn spec(&self) -> &CameraSpec {
        &self.spec
    }

    /// Fractional column position of a camera-frame slope `l / f` (0 = left edge, 120 = right edge).
    fn column_of(&self, slope: f64) -> f64 {
        (self.half_tan - slope) / (2.0 * self.half_tan) * CAMERA_COLUMNS as f64
    }

    /// Range of columns whose centres lie within the slope interval `[lo, hi]`.
    fn columns_between(&self, lo: f64, hi: f64) -> std::ops::Range<usize> {
        // Higher slope = further left = lower column.
        let first = (self.column_of(hi) - 0.5).ceil().max(0.0);
        let last = (self.column_of(lo) - 0.5).floor().min(CAMERA_COLUMNS as f64 - 1.0);
        if last < first {
            return 0..0;
        }
        first as usize..last as usize + 1
    }

    /// Renders the world seen from `pose` into `image`.
    pub fn render(&mut self, world: &World, pose: Pose, image: &mut CameraImage) {
        let fwd = Vec2::from_angle(pose.heading);
        let left = fwd.perp();
        let eye = pose.position + fwd * self.spec.offset;
        let to_cam = |p: Vec2| {
            let d = p - eye;
            Vec2::new(d.dot(fwd), d.dot(left))
        };
        self.depth = [f64::INFINITY; CAMERA_COLUMNS];
        self.colour = [BACKGROUND_COLOUR; CAMERA_COLUMNS];

        for s in &world.segments {
            if s.one_sided {
                let e = s.segment.b - s.segment.a;
                if (eye - s.segment.a).dot(Vec2::new(e.y, -e.x)) <= 0.0 {
                    continue; // a box face turned away: hidden behind the box's front faces
                }
            }
            let (mut a, mut b) = (to_cam(s.segment.a), to_cam(s.segment.b));
            if a.x < NEAR && b.x < NEAR {
                continue;
            }
            // Clip to the near plane.
            if a.x < NEAR {
                a = a + (b - a) * ((NEAR - a.x) / (b.x - a.x));
            } else if b.x < NEAR {
                b = b + (a - b) * ((NEAR - b.x) / (a.x - b.x));
            }
            let (sa, sb) = (a.y / a.x, b.y / b.x);
            let e = b - a;
            let num = a.cross(e);
            for c in self.columns_between(sa.min(sb), sa.max(sb)) {
                // Depth along column c's ray (1, slope): f = num / denom, compared before dividing.
                let denom = e.y - self.slopes[c] * e.x;
                let nearer = if denom > 0.0 {
                    num > 0.0 && num < self.depth[c] * denom
                } else if denom < 0.0 {
                    num < 0.0 && num > self.depth[c] * denom
                } else {
                    false
                };
                if nearer {
                    self.depth[c] = num / denom;
                    self.colour[c] = s.colour;
                }
            }
        }
        for k in &world.circles {
            let m = to_cam(k.circle.center);
            let r = k.circle.radius;
            if m.x + r < NEAR {
                continue;
            }
            let dist = m.length();
            let range = if dist <= r || m.x <= r {
                0..CAMERA_COLUMNS
            } else {
                let bearing = libm::atan2(m.y, m.x);
                let half = libm::asin(r / dist);
                self.columns_between(libm::tan(bearing - half), libm::tan(bearing + half))
            };
            for c in range {
                let ray = Vec2::new(1.0, self.slopes[c]);
                let len2 = ray.dot(ray);
                // Solve |f·ray − m|² = r² for the nearest f > 0.
                let b = ray.dot(m) / len2;
                let disc = b * b - (m.dot(m) - r * r) / len2;
                if disc < 0.0 {
                    continue;
                }
                let f = b - disc.sqrt();
                if f > 0.0 && f < self.depth[c] {
                    self.depth[c] = f;
                    self.colour[c] = k.colour;
                }
            }
        }
        for (c, &colour) in self.colour.iter().enumerate() {
            image.set_column(c, colour);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensor_response_is_linear_between_4_and_80_cm() {
        let s = DistanceSensorSpec::PAPER;
        assert_eq!(s.value(Some(0.0)), 255.0);
        assert_eq!(s.value(Some(0.04)), 255.0);
        assert_eq!(s.value(Some(0.80)), 0.0);
        assert_eq!(s.value(None), 0.0);
        assert!((s.value(Some(0.42)) - 127.5).abs() < 1e-9);
    }

    #[test]
    fn a_cone_averages_its_rays_and_a_single_ray_is_the_papers() {
        use crate::geometry::Segment;
        // A wall across the robot's path, 0.2 m ahead of the front sensor (body radius 0.037 m).
        let r = 0.037;
        let wall = Segment { a: Vec2::new(r + 0.2, -1.0), b: Vec2::new(r + 0.2, 1.0) };
        let world = World::new(vec![wall], Vec::new());
        let pose = Pose { position: Vec2::ZERO, heading: 0.0 };
        let paper = DistanceSensorSpec::PAPER.values(&world, pose, r)[0];
        assert!((paper - DistanceSensorSpec::PAPER.value(Some(0.2))).abs() < 1e-9);
        let cone = DistanceSensorSpec::CONE;
        let want: f64 = (0..cone.rays).map(|j| cone.value(Some(0.2 / libm::cos(cone.ray_offset(j))))).sum::<f64>()
            / cone.rays as f64;
        assert!((cone.values(&world, pose, r)[0] - want).abs() < 1e-9);
        assert!(want < paper, "oblique rays see the wall farther");
        assert_eq!(cone.ray_offset(0), -cone.cone_half_angle);
        assert_eq!(cone.ray_offset(3), 0.0);
        assert_eq!(cone.ray_offset(6), cone.cone_half_angle);
    }

    #[test]
    fn a_cone_reading_changes_in_small_steps_where_a_single_ray_jumps() {
        use crate::geometry::Segment;
        // A wall edge swept across the front sensor's axis by turning the robot.
        let r = 0.037;
        let edge = Segment { a: Vec2::new(0.3, 0.0), b: Vec2::new(0.3, 1.0) };
        let world = World::new(vec![edge], Vec::new());
        let largest_step = |spec: DistanceSensorSpec| {
            let readings: Vec<f64> = (-100..=100)
                .map(|k| spec.values(&world, Pose { position: Vec2::ZERO, heading: f64::from(k) * 0.002 }, r)[0])
                .collect();
            readings.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max)
        };
        let (single, cone) = (largest_step(DistanceSensorSpec::PAPER), largest_step(DistanceSensorSpec::CONE));
        assert!(single > 150.0, "the single ray jumps by {single}");
        assert!(cone < single / 5.0, "the cone steps by at most {cone}");
    }

    #[test]
    fn columns_are_symmetric_and_span_the_field_of_view() {
        let c = CameraSpec::PAPER;
        assert!((c.column_bearing(0) + c.column_bearing(119)).abs() < 1e-12);
        assert!(c.column_bearing(0) > 0.0, "column 0 looks left");
        let edge = libm::tan(c.field_of_view / 2.0) * (1.0 - 1.0 / 120.0);
        assert!((c.column_slope(0) - edge).abs() < 1e-12);
    }
}
