//! The arena's solid things — walls, box and cylinder obstacles, red targets — and what the robot's
//! rays and body can do with them: ray casts and contact resolution.
//!
//! All solids are flattened into a cache of segments and circles each time an object is placed,
//! moved or removed (rare), so the per-step inner loops touch only two small `Vec`s and never
//! allocate. Targets are solid: the distance sensors see them and the body cannot enter them.

use crate::geometry::{rectangle_corners, Circle, Segment, Vec2};

/// An RGB colour, 0..=255 per channel.
pub type Colour = [u8; 3];

/// Colour of walls (light neutral grey).
pub const WALL_COLOUR: Colour = [190, 190, 190];
/// Colour of obstacles (mid neutral grey).
pub const OBSTACLE_COLOUR: Colour = [140, 140, 140];
/// Colour of targets (saturated red).
pub const TARGET_COLOUR: Colour = [220, 25, 25];
/// Colour seen where a camera ray hits nothing (neutral dark grey; the camera has no range limit,
/// so this shows only through a gap in the walls or in an open arena).
pub const BACKGROUND_COLOUR: Colour = [90, 90, 90];

/// The outline of an object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A rectangle: `size` = (width along its own x, depth along its own y), rotated by `angle`.
    Box {
        /// Full side lengths, metres.
        size: Vec2,
        /// Rotation, radians counter-clockwise.
        angle: f64,
    },
    /// A cylinder of the given radius, metres.
    Cylinder {
        /// Radius, metres.
        radius: f64,
    },
}

impl Shape {
    /// Radius of the smallest circle around the centre containing the shape.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Self::Box { size, .. } => size.length() / 2.0,
            Self::Cylinder { radius } => radius,
        }
    }

    /// Distance from `p` to the surface of this shape centred at `center` (0 inside), metres.
    pub fn distance(&self, center: Vec2, p: Vec2) -> f64 {
        match *self {
            Self::Cylinder { radius } => Circle { center, radius }.distance_to(p),
            Self::Box { size, angle } => {
                let local = (p - center).rotated(-angle);
                let dx = (local.x.abs() - size.x / 2.0).max(0.0);
                let dy = (local.y.abs() - size.y / 2.0).max(0.0);
                (dx * dx + dy * dy).sqrt()
            }
        }
    }

    /// Whether this shape at `center` and `other` at `other_center` overlap by more than
    /// [`CONTACT_SLACK`] (touching is not overlapping).
    pub fn overlaps(&self, center: Vec2, other: &Shape, other_center: Vec2) -> bool {
        match (*self, *other) {
            (Self::Cylinder { radius: a }, Self::Cylinder { radius: b }) => {
                (center - other_center).length() < a + b - CONTACT_SLACK
            }
            (Self::Box { .. }, Self::Cylinder { radius }) => {
                self.distance(center, other_center) < radius - CONTACT_SLACK
            }
            (Self::Cylinder { radius }, Self::Box { .. }) => {
                other.distance(other_center, center) < radius - CONTACT_SLACK
            }
            (Self::Box { size: sa, angle: aa }, Self::Box { size: sb, angle: ab }) => {
                // Separating axes: two convex polygons are apart iff their projections onto one
                // of their edge normals are.
                let (ca, cb) = (rectangle_corners(center, sa, aa), rectangle_corners(other_center, sb, ab));
                let span = |corners: &[Vec2; 4], axis: Vec2| {
                    corners.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                        let d = c.dot(axis);
                        (lo.min(d), hi.max(d))
                    })
                };
                [aa, ab].iter().flat_map(|&a| [Vec2::from_angle(a), Vec2::from_angle(a).perp()]).all(|axis| {
                    let ((alo, ahi), (blo, bhi)) = (span(&ca, axis), span(&cb, axis));
                    ahi.min(bhi) - alo.max(blo) > CONTACT_SLACK
                })
            }
        }
    }
}

/// What an object is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectKind {
    /// A neutral-coloured obstacle.
    Obstacle,
    /// A red target, the goal of the GS behaviour (also solid).
    Target,
}

/// A movable object of the arena.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Name used by scripted events and in traces.
    pub name: String,
    /// Obstacle or target.
    pub kind: ObjectKind,
    /// Outline.
    pub shape: Shape,
    /// Centre, metres.
    pub center: Vec2,
    /// Whether it is in the arena now.
    pub present: bool,
}

impl Object {
    /// Distance from `p` to the object's surface (0 inside).
    pub fn distance_to(&self, p: Vec2) -> f64 {
        self.shape.distance(self.center, p)
    }

    fn colour(&self) -> Colour {
        match self.kind {
            ObjectKind::Obstacle => OBSTACLE_COLOUR,
            ObjectKind::Target => TARGET_COLOUR,
        }
    }
}

/// Which solid a ray or the body touched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Solid {
    /// Wall number `n` (in arena order).
    Wall(usize),
    /// Object number `n` (in arena order: obstacles, then targets).
    Object(usize),
}

/// A segment of the cache with its owner and shaded colour.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SolidSegment {
    pub segment: Segment,
    pub owner: Solid,
    pub colour: Colour,
    /// Seen only from its outer side (a box edge, counter-clockwise: outside is on the right).
    pub one_sided: bool,
    /// Midpoint and half-length: a bounding circle for culling rays by range.
    pub mid: Vec2,
    pub half_length: f64,
}

impl SolidSegment {
    fn new(segment: Segment, owner: Solid, colour: Colour, one_sided: bool) -> Self {
        let mid = (segment.a + segment.b) * 0.5;
        let half_length = (segment.b - segment.a).length() * 0.5;
        Self { segment, owner, colour, one_sided, mid, half_length }
    }
}

/// A circle of the cache with its owner and colour.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SolidCircle {
    pub circle: Circle,
    pub owner: Solid,
    pub colour: Colour,
}

/// A ray's first hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Distance along the (unit) ray, metres.
    pub distance: f64,
    /// What was hit.
    pub solid: Solid,
}

/// Walls plus objects, with the flattened cache used by rays and contacts.
#[derive(Clone, Debug)]
pub struct World {
    walls: Vec<Segment>,
    objects: Vec<Object>,
    pub(crate) segments: Vec<SolidSegment>,
    pub(crate) circles: Vec<SolidCircle>,
}

/// Mild, fixed directional shading so that faces at different angles differ a little in brightness.
fn shade(colour: Colour, segment: &Segment) -> Colour {
    let d = segment.b - segment.a;
    let len = d.length();
    let facing = if len > 0.0 { (d.perp().dot(Vec2::new(0.6, 0.8)) / len).abs() } else { 1.0 };
    let k = 0.85 + 0.15 * facing;
    colour.map(|c| (f64::from(c) * k).round() as u8)
}

impl World {
    /// A world of `walls` and `objects`.
    pub fn new(walls: Vec<Segment>, objects: Vec<Object>) -> Self {
        let mut w = Self { walls, objects, segments: Vec::new(), circles: Vec::new() };
        w.rebuild();
        w
    }

    /// The walls.
    pub fn walls(&self) -> &[Segment] {
        &self.walls
    }

    /// The objects (present or not).
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// Number of primitive solids rays are tested against (segments plus circles).
    pub fn solid_count(&self) -> usize {
        self.segments.len() + self.circles.len()
    }

    /// Index of the object called `name`.
    pub fn object_index(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }

    /// Places object `index` at `center` (present) or removes it (`None`). Unknown indices are ignored.
    pub fn set_object(&mut self, index: usize, center: Option<Vec2>) {
        if let Some(o) = self.objects.get_mut(index) {
            match center {
                Some(c) => {
                    o.center = c;
                    o.present = true;
                }
                None => o.present = false,
            }
            self.rebuild();
        }
    }

    fn rebuild(&mut self) {
        self.segments.clear();
        self.circles.clear();
        for (i, w) in self.walls.iter().enumerate() {
            self.segments.push(SolidSegment::new(*w, Solid::Wall(i), shade(WALL_COLOUR, w), false));
        }
        for (i, o) in self.objects.iter().enumerate().filter(|(_, o)| o.present) {
            match o.shape {
                Shape::Cylinder { radius } => self.circles.push(SolidCircle {
                    circle: Circle { center: o.center, radius },
                    owner: Solid::Object(i),
                    colour: o.colour(),
                }),
                Shape::Box { size, angle } => {
                    let c = rectangle_corners(o.center, size, angle);
                    for k in 0..4 {
                        let segment = Segment { a: c[k], b: c[(k + 1) % 4] };
                        self.segments.push(SolidSegment::new(
                            segment,
                            Solid::Object(i),
                            shade(o.colour(), &segment),
                            true,
                        ));
                    }
                }
            }
        }
    }

    /// The first solid along the ray `origin + s·dir` (unit `dir`) within `max_distance` metres.
    pub fn cast(&self, origin: Vec2, dir: Vec2, max_distance: f64) -> Option<RayHit> {
        let mut best = max_distance;
        let mut solid = None;
        for s in &self.segments {
            let reach = best + s.half_length;
            if (s.mid - origin).length_squared() > reach * reach {
                continue; // wholly beyond the nearest hit so far
            }
            if let Some(d) = s.segment.ray_hit(origin, dir) {
                if d < best {
                    best = d;
                    solid = Some(s.owner);
                }
            }
        }
        for c in &self.circles {
            if let Some(d) = c.circle.ray_hit(origin, dir) {
                if d < best {
                    best = d;
                    solid = Some(c.owner);
                }
            }
        }
        solid.map(|solid| RayHit { distance: best, solid })
    }

    /// Distance from `p` to the nearest solid surface, with that solid (`None` in an empty world).
    pub fn clearance(&self, p: Vec2) -> Option<(f64, Solid)> {
        let mut best: Option<(f64, Solid)> = None;
        let mut consider = |d: f64, s: Solid| {
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, s));
            }
        };
        for (i, w) in self.walls.iter().enumerate() {
            consider(w.distance_to(p), Solid::Wall(i));
        }
        for (i, o) in self.objects.iter().enumerate().filter(|(_, o)| o.present) {
            consider(o.distance_to(p), Solid::Object(i));
        }
        best
    }

    /// The deepest overlap of a disc (`center`, `radius`) with any solid but `except`: (depth,
    /// unit push-out direction, solid). `None` when nothing overlaps by more than `tolerance` metres.
    fn deepest_overlap(
        &self,
        center: Vec2,
        radius: f64,
        tolerance: f64,
        except: Option<Solid>,
    ) -> Option<(f64, Vec2, Solid)> {
        let mut best: Option<(f64, Vec2, Solid)> = None;
        let mut offer = |depth: f64, normal: Vec2, solid: Solid| {
            if depth > tolerance && best.is_none_or(|(b, _, _)| depth > b) {
                best = Some((depth, normal, solid));
            }
        };
        // Depth and push-out normal of the disc against a surface whose nearest point is `closest`.
        let against = |closest: Vec2| {
            let away = center - closest;
            let d2 = away.length_squared();
            (d2 < radius * radius).then(|| {
                let dist = d2.sqrt();
                (radius - dist, if dist > 0.0 { away * (1.0 / dist) } else { Vec2::new(1.0, 0.0) })
            })
        };
        for s in self.segments.iter().filter(|s| Some(s.owner) != except) {
            if let Some((depth, normal)) = against(s.segment.closest_point(center)) {
                offer(depth, normal, s.owner);
            }
        }
        for c in self.circles.iter().filter(|c| Some(c.owner) != except) {
            let away = center - c.circle.center;
            let d = away.length();
            if d < c.circle.radius {
                // Centre inside the cylinder: the disc must travel `radius + r − d` along the
                // outward normal `away / d` to just touch the surface (along +x from the axis).
                let normal = if d > 0.0 { away * (1.0 / d) } else { Vec2::new(1.0, 0.0) };
                offer(radius + c.circle.radius - d, normal, c.owner);
            } else if let Some((depth, normal)) = against(c.circle.center + away * (c.circle.radius / d)) {
                offer(depth, normal, c.owner);
            }
        }
        best
    }

    /// Whether a disc overlaps any solid by more than `tolerance` metres, or has its centre inside a box.
    pub fn overlaps(&self, center: Vec2, radius: f64, tolerance: f64) -> bool {
        self.overlaps_except(center, radius, tolerance, None)
    }

    /// [`Self::overlaps`], ignoring the solid `except` (e.g. the object about to be moved).
    pub fn overlaps_except(&self, center: Vec2, radius: f64, tolerance: f64, except: Option<Solid>) -> bool {
        self.deepest_overlap(center, radius, tolerance, except).is_some()
            || self
                .objects
                .iter()
                .enumerate()
                .any(|(i, o)| o.present && Some(Solid::Object(i)) != except && o.distance_to(center) == 0.0)
    }

    /// Moves a disc from the valid position `from` towards `to` without entering any solid.
    ///
    /// Overlaps are pushed out along the contact normal (so the disc slides along surfaces); if
    /// a few pushes cannot clear every overlap (a gap narrower than the disc), the disc stays at
    /// `from`. Returns the final centre and the solid first touched, if any.
    pub fn resolve_motion(&self, from: Vec2, to: Vec2, radius: f64) -> (Vec2, Option<Solid>) {
        const TOLERANCE: f64 = 1e-12;
        let mut p = to;
        let mut touched = None;
        for _ in 0..8 {
            match self.deepest_overlap(p, radius, TOLERANCE, None) {
                None => break,
                Some((depth, normal, solid)) => {
                    touched.get_or_insert(solid);
                    p = p + normal * depth;
                }
            }
        }
        if touched.is_some() && self.overlaps(p, radius, CONTACT_SLACK) {
            return (from, touched);
        }
        (p, touched)
    }
}

/// Overlap, metres, below which a resolved disc counts as touching rather than penetrating.
pub const CONTACT_SLACK: f64 = 1e-9;

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed_world() -> World {
        let walls = vec![Segment { a: Vec2::new(1.0, -1.0), b: Vec2::new(1.0, 1.0) }];
        let objects = vec![Object {
            name: "cube".into(),
            kind: ObjectKind::Obstacle,
            shape: Shape::Box { size: Vec2::new(0.2, 0.2), angle: 0.0 },
            center: Vec2::new(0.0, 0.5),
            present: true,
        }];
        World::new(walls, objects)
    }

    #[test]
    fn casts_hit_the_nearest_solid() {
        let w = boxed_world();
        let hit = w.cast(Vec2::ZERO, Vec2::new(0.0, 1.0), 5.0).unwrap();
        assert!((hit.distance - 0.4).abs() < 1e-12);
        assert_eq!(hit.solid, Solid::Object(0));
        assert_eq!(w.cast(Vec2::ZERO, Vec2::new(1.0, 0.0), 5.0).unwrap().solid, Solid::Wall(0));
        assert!(w.cast(Vec2::ZERO, Vec2::new(1.0, 0.0), 0.5).is_none(), "beyond range");
    }

    #[test]
    fn removing_an_object_clears_it_from_rays() {
        let mut w = boxed_world();
        w.set_object(0, None);
        assert!(w.cast(Vec2::ZERO, Vec2::new(0.0, 1.0), 5.0).is_none());
        w.set_object(0, Some(Vec2::new(0.0, -0.5)));
        assert!(w.cast(Vec2::ZERO, Vec2::new(0.0, -1.0), 5.0).is_some());
    }

    #[test]
    fn motion_into_a_wall_slides_along_it() {
        let w = boxed_world();
        let r = 0.037;
        let from = Vec2::new(1.0 - r, 0.0);
        let (p, touched) = w.resolve_motion(from, Vec2::new(1.0 - r + 0.002, 0.001), r);
        assert_eq!(touched, Some(Solid::Wall(0)));
        assert!((p.x - (1.0 - r)).abs() < 1e-12 && (p.y - 0.001).abs() < 1e-12, "{p:?}");
    }

    #[test]
    fn box_distance_is_exact() {
        let w = boxed_world();
        let o = &w.objects()[0];
        assert!((o.distance_to(Vec2::new(0.0, 0.0)) - 0.4).abs() < 1e-12);
        assert!((o.distance_to(Vec2::new(0.4, 0.9)) - 0.3f64.hypot(0.3)).abs() < 1e-12);
        assert_eq!(o.distance_to(Vec2::new(0.05, 0.5)), 0.0);
    }

    #[test]
    fn a_centre_inside_a_cylinder_is_pushed_out_along_its_normal() {
        let pillar = Object {
            name: "pillar".into(),
            kind: ObjectKind::Obstacle,
            shape: Shape::Cylinder { radius: 0.1 },
            center: Vec2::ZERO,
            present: true,
        };
        let w = World::new(Vec::new(), vec![pillar]);
        let r = 0.037;
        // 2 cm from the axis, at 45°: pushed out along that bearing to just touch the surface.
        let inside = Vec2::new(0.02, 0.02) * std::f64::consts::FRAC_1_SQRT_2;
        let (depth, normal, solid) = w.deepest_overlap(inside, r, 0.0, None).unwrap();
        assert_eq!(solid, Solid::Object(0));
        assert!((depth - (r + 0.1 - 0.02)).abs() < 1e-12, "{depth}");
        assert!((normal - Vec2::new(1.0, 1.0) * std::f64::consts::FRAC_1_SQRT_2).length() < 1e-12, "{normal:?}");
        let out = inside + normal * depth;
        assert!((out.length() - (0.1 + r)).abs() < 1e-12, "{out:?}");
        // On the axis: along +x, as far.
        let (depth, normal, _) = w.deepest_overlap(Vec2::ZERO, r, 0.0, None).unwrap();
        assert_eq!((depth, normal), (r + 0.1, Vec2::new(1.0, 0.0)));
        // Ignoring the pillar, nothing overlaps.
        assert!(!w.overlaps_except(inside, r, 0.0, Some(Solid::Object(0))));
        assert!(w.overlaps(inside, r, 0.0));
    }

    #[test]
    fn shapes_overlap_exactly_not_by_bounding_circles() {
        let cube = Shape::Box { size: Vec2::new(0.2, 0.2), angle: 0.0 };
        let disc = Shape::Cylinder { radius: 0.05 };
        // Disc near the corner: inside the cube's bounding circle, clear of the cube.
        assert!(!cube.overlaps(Vec2::ZERO, &disc, Vec2::new(0.14, 0.14)));
        assert!(!disc.overlaps(Vec2::new(0.14, 0.14), &cube, Vec2::ZERO));
        assert!(cube.overlaps(Vec2::ZERO, &disc, Vec2::new(0.14, 0.0)));
        assert!(disc.overlaps(Vec2::new(0.0, 0.0), &disc, Vec2::new(0.09, 0.0)));
        assert!(!disc.overlaps(Vec2::new(0.0, 0.0), &disc, Vec2::new(0.1, 0.0)), "touching is not overlapping");
        // A cube turned 45° with a corner between two cubes' faces, and one whose corner enters.
        let diamond = Shape::Box { size: Vec2::new(0.2, 0.2), angle: std::f64::consts::FRAC_PI_4 };
        let half_diagonal = 0.1 * std::f64::consts::SQRT_2;
        assert!(!cube.overlaps(Vec2::ZERO, &diamond, Vec2::new(0.1 + half_diagonal + 0.001, 0.0)));
        assert!(cube.overlaps(Vec2::ZERO, &diamond, Vec2::new(0.1 + half_diagonal - 0.001, 0.0)));
        // Two cubes apart along the diagonal only (their axis-aligned projections overlap on x).
        assert!(!cube.overlaps(Vec2::ZERO, &diamond, Vec2::new(0.15, 0.15 + half_diagonal)));
        assert!(cube.overlaps(Vec2::ZERO, &cube, Vec2::new(0.15, 0.15)));
        assert!(!cube.overlaps(Vec2::ZERO, &cube, Vec2::new(0.2, 0.0)), "touching faces");
    }
}
