//! The robot's senses: the paper's 8 long-range distance sensors and the 120-column camera.
//!
//! **Distance sensors.** One sensor every 45°, sensor 0 facing forward, counter-clockwise, each on
//! the body surface (body radius from the centre). A ray's distance `d` is measured from there:
//! value = 255 for `d ≤ 0.04 m`, falling linearly to 0 at `d ≥ 0.80 m` (`255 · (0.80 − d) / 0.76`).
//! The paper models each sensor as a **single ray** ([`DistanceSensorSpec::PAPER`], the default).
//! A single ray makes a reading jump (e.g. 230 ↔ 5) whenever it grazes an edge, so a reading is
//! not continuous in the pose, and a memoryless controller can lock into a step-to-step flicker
//! there. Eight single rays also leave blind wedges between them: a 2 cm board's tip ahead of
//! the robot, 1–2 cm off its axis, falls between the forward ray and the 45° rays until contact.
//! A sensor can instead be a beam of [`DistanceSensorSpec::rays`] rays fanned evenly over
//! ±[`DistanceSensorSpec::cone_half_angle`] from its axis, read in one of two ways ([`Beam`]):
//! - [`DistanceSensorSpec::CONE`], 7 rays over ±10°, reads the **mean** of its rays' values, so an
//!   edge entering the beam moves the reading in steps of 1/7 (but a thin object is diluted);
//! - [`DistanceSensorSpec::LOBE`], 9 rays over ±30°, reads the **nearest** surface in a
//!   sensitivity lobe whose range shrinks off the axis (80 cm on it, 16 cm at ±30°), as a real
//!   infrared or ultrasonic beam does. The eight lobes overlap and leave no blind wedge, while a
//!   passage's side walls, seen far off the axis, stay out of the forward reading.
//!
//! The forward sensor alone can instead read a **strip** ([`ForwardStrip`],
//! [`DistanceSensorSpec::FRONT_STRIP`]): the nearest surface that the body would sweep driving
//! straight ahead, found by parallel rays across the body's width. It sees a board's tip on the
//! robot's path, which the octagon's rays miss, and nothing beside the path, so a passage as wide
//! as the body stays open; the other seven sensors stay the paper's single rays.
//!
//! Noise, if enabled, is seeded Gaussian added to the reading before clamping to 0..255.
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
    /// How a beam's rays make one reading (irrelevant for a single ray).
    pub beam: Beam,
    /// The forward sensor's strip, read instead of its beam (`None` = the beam, as the others).
    pub forward_strip: Option<ForwardStrip>,
}

/// The forward sensor as a strip: `rays` rays parallel to the heading, spread evenly across
/// ±`half_width` of the axis, each starting at the body surface. A ray's distance is measured from
/// the plane tangent to the body at the sensor, and the sensor reads the nearest (largest value).
/// With `half_width` the body radius the strip is the path the body sweeps driving straight on;
/// an object is seen in it if it is wider than the rays' spacing `2·half_width / (rays − 1)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardStrip {
    /// Half the strip's width, metres.
    pub half_width: f64,
    /// Parallel rays across the strip, edge to edge (at least 2).
    pub rays: usize,
}

/// How the rays of one sensor's beam make its reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beam {
    /// The mean of the rays' values.
    Mean,
    /// The largest of the rays' values, each ray's range scaled by the lobe
    /// `1 − (1 − edge_reach)·(θ / cone_half_angle)²` at bearing `θ` from the axis: the nearest
    /// surface in the lobe, a surface at distance `d` on a ray of reach `k` reading as `d / k`.
    Lobe {
        /// The range at the beam's edge as a fraction of the range on its axis, in (0, 1].
        edge_reach: f64,
    },
}

impl DistanceSensorSpec {
    /// The paper's sensors: 4–80 cm, single rays, no noise.
    pub const PAPER: Self = Self {
        min_range: 0.04,
        max_range: 0.80,
        noise_std: 0.0,
        rays: 1,
        cone_half_angle: 0.0,
        beam: Beam::Mean,
        forward_strip: None,
    };

    /// The paper's range and response with each sensor a beam of 7 rays over ±10°.
    pub const CONE: Self = Self { rays: 7, cone_half_angle: 10.0 * std::f64::consts::PI / 180.0, ..Self::PAPER };

    /// The paper's range and response with each sensor the nearest surface in a lobe of 9 rays
    /// over ±30° whose reach falls to a fifth (16 cm) at the edge.
    pub const LOBE: Self = Self {
        rays: 9,
        cone_half_angle: 30.0 * std::f64::consts::PI / 180.0,
        beam: Beam::Lobe { edge_reach: 0.2 },
        ..Self::PAPER
    };

    /// The paper's sensors, but the forward one reads the strip the body sweeps: 9 parallel rays
    /// across the e-puck's width (±3.7 cm, 9.25 mm apart).
    pub const FRONT_STRIP: Self =
        Self { forward_strip: Some(ForwardStrip { half_width: 0.037, rays: 9 }), ..Self::PAPER };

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

    /// Reach of ray `j` as a fraction of the range on the axis (1 unless the beam is a lobe).
    pub fn ray_reach(&self, j: usize) -> f64 {
        match self.beam {
            Beam::Lobe { edge_reach } if self.rays > 1 && self.cone_half_angle > 0.0 => {
                let relative = self.ray_offset(j) / self.cone_half_angle;
                1.0 - (1.0 - edge_reach) * relative * relative
            }
            _ => 1.0,
        }
    }

    /// The noise-free values (0..255) of the 8 sensors, each its beam's reading ([`Beam`]).
    pub fn values(&self, world: &World, pose: Pose, body_radius: f64) -> [f64; SENSOR_COUNT] {
        let rays = self.rays.max(1);
        let forward = Vec2::from_angle(pose.heading);
        let mut out = [0.0; SENSOR_COUNT];
        for (i, v) in out.iter_mut().enumerate() {
            let axis = to_world(SENSOR_DIRECTIONS[i], forward);
            if let (0, Some(strip)) = (i, self.forward_strip) {
                *v = self.strip_value(world, pose, axis, body_radius, strip);
                continue;
            }
            let origin = pose.position + axis * body_radius;
            let ray = |j| {
                let reach = self.ray_reach(j);
                let hit = world.cast(origin, axis.rotated(self.ray_offset(j)), self.max_range * reach);
                self.value(hit.map(|h| h.distance / reach))
            };
            *v = match self.beam {
                Beam::Mean => (0..rays).map(ray).sum::<f64>() / rays as f64,
                Beam::Lobe { .. } => (0..rays).map(ray).fold(0.0, f64::max),
            };
        }
        out
    }

    /// The reading of `strip` along `axis` (a unit vector) of a body of `body_radius` at `pose`.
    fn strip_value(&self, world: &World, pose: Pose, axis: Vec2, body_radius: f64, strip: ForwardStrip) -> f64 {
        let across = Vec2::new(-axis.y, axis.x);
        let rays = strip.rays.max(2);
        (0..rays)
            .map(|j| {
                let lateral = strip.half_width * (2.0 * j as f64 / (rays - 1) as f64 - 1.0);
                // Where the ray leaves the body, and how far that lies behind the tangent plane.
                let ahead = (body_radius * body_radius - lateral * lateral).max(0.0).sqrt();
                let behind = body_radius - ahead;
                let start = pose.position + across * lateral + axis * ahead;
                let hit = world.cast(start, axis, self.max_range + behind);
                self.value(hit.map(|h| (h.distance - behind).max(0.0)))
            })
            .fold(0.0, f64::max)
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

    /// A board seen end-on, 2 cm wide: its long side `y = 0.015` runs from 6 cm ahead of the front
    /// sensor away from the robot, parallel to the heading.
    fn board_tip_ahead(r: f64) -> World {
        use crate::geometry::Segment;
        World::new(vec![Segment { a: Vec2::new(r + 0.06, 0.015), b: Vec2::new(r + 0.5, 0.015) }], Vec::new())
    }

    #[test]
    fn a_lobe_sees_a_thin_boards_tip_that_falls_between_the_single_rays() {
        let r = 0.037;
        let world = board_tip_ahead(r);
        let pose = Pose { position: Vec2::ZERO, heading: 0.0 };
        assert_eq!(DistanceSensorSpec::PAPER.values(&world, pose, r), [0.0; SENSOR_COUNT], "no ray sees it");
        let lobe = DistanceSensorSpec::LOBE;
        // The nearest hit is on the ray 7.5° to the left (j = 5 of 9), 1.5 cm / sin 7.5° away.
        assert!((lobe.ray_offset(5) - 7.5f64.to_radians()).abs() < 1e-12);
        let d = 0.015 / libm::sin(lobe.ray_offset(5));
        let want = lobe.value(Some(d / lobe.ray_reach(5)));
        let got = lobe.values(&world, pose, r);
        assert!((got[0] - want).abs() < 1e-9, "{} against {want}", got[0]);
        assert!(got[0] > 200.0, "the tip reads as near: {}", got[0]);
    }

    #[test]
    fn a_forward_strip_sees_a_boards_tip_on_the_path_and_nothing_beside_it() {
        use crate::geometry::Segment;
        let r = 0.037;
        let pose = Pose { position: Vec2::ZERO, heading: 0.0 };
        let strip = DistanceSensorSpec::FRONT_STRIP;
        // The end of a 2 cm board, 0.5–2.5 cm off the axis and 6 cm ahead of the front sensor,
        // which the single rays miss: measured from the tangent plane at the sensor.
        let end = Segment { a: Vec2::new(r + 0.06, 0.005), b: Vec2::new(r + 0.06, 0.025) };
        let sides = [0.005, 0.025].map(|y| Segment { a: Vec2::new(r + 0.06, y), b: Vec2::new(r + 0.5, y) });
        let board = World::new(vec![end, sides[0], sides[1]], Vec::new());
        assert_eq!(DistanceSensorSpec::PAPER.values(&board, pose, r), [0.0; SENSOR_COUNT], "no single ray sees it");
        let got = strip.values(&board, pose, r);
        assert!((got[0] - strip.value(Some(0.06))).abs() < 1e-9, "{}", got[0]);
        assert_eq!(got[1..], [0.0; SENSOR_COUNT - 1], "the other seven stay single rays");
        // A wall beside the path (4 cm off the axis, beyond the body's 3.7 cm) is not in the strip.
        let beside = World::new(vec![Segment { a: Vec2::new(0.05, 0.04), b: Vec2::new(0.5, 0.04) }], Vec::new());
        assert_eq!(strip.values(&beside, pose, r)[0], 0.0);
        // Straight ahead the strip reads as the paper's forward ray does.
        let wall = World::new(vec![Segment { a: Vec2::new(r + 0.2, -1.0), b: Vec2::new(r + 0.2, 1.0) }], Vec::new());
        let (paper, front) = (DistanceSensorSpec::PAPER.values(&wall, pose, r), strip.values(&wall, pose, r));
        assert!((front[0] - paper[0]).abs() < 1e-9 && front[1..] == paper[1..], "{front:?} against {paper:?}");
        // A surface across the strip's edge ray, ahead of the body but behind the tangent plane,
        // reads 255.
        let touching = World::new(vec![Segment { a: Vec2::new(0.03, 0.033), b: Vec2::new(0.03, 0.1) }], Vec::new());
        assert_eq!(strip.values(&touching, pose, r)[0], 255.0);
    }

    #[test]
    fn a_lobes_reach_falls_to_its_edge_reach_off_the_axis() {
        use crate::geometry::Segment;
        let lobe = DistanceSensorSpec::LOBE;
        let Beam::Lobe { edge_reach } = lobe.beam else { panic!("LOBE is a lobe") };
        assert_eq!(lobe.ray_reach(4), 1.0);
        assert!((lobe.ray_reach(0) - edge_reach).abs() < 1e-12 && (lobe.ray_reach(8) - edge_reach).abs() < 1e-12);
        assert_eq!(lobe.ray_reach(2), lobe.ray_reach(6));
        assert_eq!(DistanceSensorSpec::CONE.ray_reach(0), 1.0, "a mean beam has no lobe");
        // A 1 mm mark across the beam's edge ray: seen within the edge's reach, and as if
        // `1 / edge_reach` times as far; beyond that reach, not at all.
        let r = 0.037;
        let pose = Pose { position: Vec2::ZERO, heading: 0.0 };
        let edge = Vec2::from_angle(lobe.ray_offset(8));
        let mark = |d: f64| {
            let c = Vec2::new(r, 0.0) + edge * d;
            let across = Vec2::new(-edge.y, edge.x) * 0.0005;
            World::new(vec![Segment { a: c - across, b: c + across }], Vec::new())
        };
        let near = lobe.values(&mark(0.1), pose, r)[0];
        assert!((near - lobe.value(Some(0.1 / edge_reach))).abs() < 1e-6, "{near}");
        assert_eq!(lobe.values(&mark(0.3), pose, r)[0], 0.0, "0.3 m is beyond the edge's reach");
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
