//! Plane geometry in metres: vectors, segments, circles, ray casts and point distances.
//!
//! Everything is `f64` and free of allocation; these are the inner loops of the simulator.

use std::ops::{Add, Mul, Neg, Sub};

/// A point or vector in the arena plane, metres.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Vec2 {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
}

impl Vec2 {
    /// The origin.
    pub const ZERO: Self = Self { x: 0.0, y: 0.0 };

    /// A vector from coordinates.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector at `angle` radians from +x, counter-clockwise.
    pub fn from_angle(angle: f64) -> Self {
        let (s, c) = libm::sincos(angle);
        Self { x: c, y: s }
    }

    /// Dot product.
    pub fn dot(self, o: Self) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// z-component of the cross product.
    pub fn cross(self, o: Self) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// Euclidean length.
    pub fn length(self) -> f64 {
        self.dot(self).sqrt()
    }

    /// Squared length.
    pub fn length_squared(self) -> f64 {
        self.dot(self)
    }

    /// Rotated 90° counter-clockwise.
    pub fn perp(self) -> Self {
        Self { x: -self.y, y: self.x }
    }

    /// Rotated by `angle` radians counter-clockwise.
    pub fn rotated(self, angle: f64) -> Self {
        let (s, c) = libm::sincos(angle);
        Self { x: c * self.x - s * self.y, y: s * self.x + c * self.y }
    }
}

impl Add for Vec2 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y }
    }
}

impl Sub for Vec2 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y }
    }
}

impl Mul<f64> for Vec2 {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        Self { x: self.x * k, y: self.y * k }
    }
}

impl Neg for Vec2 {
    type Output = Self;
    fn neg(self) -> Self {
        Self { x: -self.x, y: -self.y }
    }
}

/// A line segment from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start, metres.
    pub a: Vec2,
    /// End, metres.
    pub b: Vec2,
}

impl Segment {
    /// The closest point of the segment to `p`.
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let d = self.b - self.a;
        let len2 = d.dot(d);
        if len2 <= 0.0 {
            return self.a;
        }
        let t = ((p - self.a).dot(d) / len2).clamp(0.0, 1.0);
        self.a + d * t
    }

    /// Distance from `p` to the segment.
    pub fn distance_to(&self, p: Vec2) -> f64 {
        (p - self.closest_point(p)).length()
    }

    /// Distance along the ray `origin + s·dir` (s ≥ 0, `dir` need not be unit: `s` is in units of
    /// `|dir|`) to the segment, if it is hit.
    pub fn ray_hit(&self, origin: Vec2, dir: Vec2) -> Option<f64> {
        let e = self.b - self.a;
        let denom = dir.cross(e);
        let w = self.a - origin;
        // s = w×e / denom ≥ 0 and t = w×dir / denom ∈ [0, 1], tested before dividing.
        let (s_num, t_num) = (w.cross(e), w.cross(dir));
        let hit = if denom > 0.0 {
            s_num >= 0.0 && t_num >= 0.0 && t_num <= denom
        } else if denom < 0.0 {
            s_num <= 0.0 && t_num <= 0.0 && t_num >= denom
        } else {
            false
        };
        hit.then(|| s_num / denom)
    }
}

/// A circle (a cylinder seen from above).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Centre, metres.
    pub center: Vec2,
    /// Radius, metres.
    pub radius: f64,
}

impl Circle {
    /// Distance from `p` to the circle's boundary if `p` is outside, else 0.
    pub fn distance_to(&self, p: Vec2) -> f64 {
        ((p - self.center).length() - self.radius).max(0.0)
    }

    /// Distance along the ray `origin + s·dir` (unit `dir`, s ≥ 0) to the circle's boundary.
    /// A ray starting inside reports 0.
    pub fn ray_hit(&self, origin: Vec2, dir: Vec2) -> Option<f64> {
        let m = origin - self.center;
        let b = m.dot(dir);
        let c = m.dot(m) - self.radius * self.radius;
        if c <= 0.0 {
            return Some(0.0);
        }
        if b > 0.0 {
            return None;
        }
        let disc = b * b - c;
        (disc >= 0.0).then(|| -b - disc.sqrt())
    }
}

/// The four corners of a rectangle of `size` (width along its own x, height along y) centred at
/// `center` and rotated by `angle` radians, counter-clockwise order.
pub fn rectangle_corners(center: Vec2, size: Vec2, angle: f64) -> [Vec2; 4] {
    let (hx, hy) = (size.x / 2.0, size.y / 2.0);
    [Vec2::new(-hx, -hy), Vec2::new(hx, -hy), Vec2::new(hx, hy), Vec2::new(-hx, hy)].map(|c| center + c.rotated(angle))
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut w = a % TAU;
    if w > PI {
        w -= TAU;
    } else if w <= -PI {
        w += TAU;
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_ray_and_distance() {
        let s = Segment { a: Vec2::new(1.0, -1.0), b: Vec2::new(1.0, 1.0) };
        assert_eq!(s.ray_hit(Vec2::ZERO, Vec2::new(1.0, 0.0)), Some(1.0));
        assert_eq!(s.ray_hit(Vec2::ZERO, Vec2::new(-1.0, 0.0)), None);
        assert_eq!(s.ray_hit(Vec2::ZERO, Vec2::new(1.0, 2.0)), None, "passes above the end");
        let hit = s.ray_hit(Vec2::ZERO, Vec2::from_angle(std::f64::consts::FRAC_PI_4)).unwrap();
        assert!((hit - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.distance_to(Vec2::new(3.0, 0.0)), 2.0);
        assert_eq!(s.distance_to(Vec2::new(1.0, 4.0)), 3.0);
    }

    #[test]
    fn circle_ray_and_distance() {
        let c = Circle { center: Vec2::new(2.0, 0.0), radius: 0.5 };
        assert_eq!(c.ray_hit(Vec2::ZERO, Vec2::new(1.0, 0.0)), Some(1.5));
        assert_eq!(c.ray_hit(Vec2::ZERO, Vec2::new(0.0, 1.0)), None);
        assert_eq!(c.ray_hit(Vec2::new(2.0, 0.1), Vec2::new(0.0, 1.0)), Some(0.0));
        assert_eq!(c.distance_to(Vec2::new(2.0, 2.0)), 1.5);
    }

    #[test]
    fn rectangle_and_angles() {
        let r = rectangle_corners(Vec2::new(1.0, 1.0), Vec2::new(2.0, 1.0), std::f64::consts::FRAC_PI_2);
        assert!((r[0] - Vec2::new(1.5, 0.0)).length() < 1e-12);
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5) + 0.5).abs() < 1e-15);
    }
}
