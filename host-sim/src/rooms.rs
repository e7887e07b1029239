//! Seeded random rooms: unseen arenas for testing whether learned behaviours generalise.
//!
//! The built-in arenas are the paper's; the pipeline's choices are made in them, so they cannot
//! also show how a chosen controller does in rooms it has never met. [`room`] draws such a room
//! from a seed: a rectangular border, 3–5 boxes and cylinders (one that finds no room after a few
//! shapes is left out), one red object and a start pose.
//! The same seed gives the same room, bit for bit, and the room is an ordinary validated
//! [`Arena`], whose [`room_toml`] source can be written to a file and loaded again.
//!
//! **Every room is solvable.** Each solid's bounding circle keeps [`ROOM_GAP`] from every other
//! solid's and from the border. The gap is wider than the robot, so the free space is connected
//! and the red object can be reached from the start.
//!
//! **No thin boards.** Box sides are at least [`MIN_BOX_SIDE`]. A 2 cm board seen end-on falls
//! between the eight single rays for every controller, the teachers included (`docs/oa-teacher.md`),
//! so it would test the sensor model rather than what was learned.

use std::fmt::Write;

use modrc_core::rng::{mix64, SplitMix64};
use rand_core::RngCore;

use crate::arena::{Arena, ArenaError};
use crate::geometry::Vec2;
use crate::robot::RobotSpec;

/// Free space kept between any two solids' bounding circles, and between them and the border,
/// metres (about twice the robot's diameter).
pub const ROOM_GAP: f64 = 0.15;

/// Shortest side of a box, metres.
pub const MIN_BOX_SIDE: f64 = 0.05;

/// Radius of the red object, metres (as in the paper's scenarios).
pub const TARGET_RADIUS: f64 = 0.06;

/// Range of the border's width, metres (centred on the origin).
pub const WIDTH_RANGE: (f64, f64) = (1.2, 1.8);

/// Range of the border's height, metres.
pub const HEIGHT_RANGE: (f64, f64) = (0.9, 1.3);

/// Obstacles drawn per room, `min..=max` (one that finds no place is left out).
pub const OBSTACLES: (u64, u64) = (3, 5);

/// Shortest distance from the start to the red object's centre, metres.
pub const MIN_START_TO_TARGET: f64 = 0.6;

/// Prefix of a room's name: room `seed` is called `room-<seed>`.
pub const ROOM_PREFIX: &str = "room-";

const PLACEMENT_TRIES: usize = 500;
const SHAPE_TRIES: usize = 8;

/// A solid placed so far: centre and bounding radius, metres.
#[derive(Clone, Copy)]
struct Disc {
    center: Vec2,
    r: f64,
}

impl Disc {
    fn clear_of(&self, o: &Disc, gap: f64) -> bool {
        (self.center - o.center).length() >= self.r + o.r + gap
    }
}

struct Draw(SplitMix64);

impl Draw {
    /// Uniform in `lo..hi`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + crate::supervisor::uniform(&mut self.0) * (hi - lo)
    }

    /// A disc of radius `r` inside the border `(half_w, half_h)`, `gap` clear of it and of every
    /// disc in `placed`, for which `accept` holds, if one is found.
    fn place(
        &mut self,
        r: f64,
        (half_w, half_h): (f64, f64),
        gap: f64,
        placed: &[Disc],
        accept: impl Fn(&Disc) -> bool,
    ) -> Option<Disc> {
        let (mx, my) = (half_w - r - gap, half_h - r - gap);
        if mx <= 0.0 || my <= 0.0 {
            return None;
        }
        (0..PLACEMENT_TRIES).find_map(|_| {
            let center = Vec2::new(self.uniform(-mx, mx), self.uniform(-my, my));
            let d = Disc { center, r };
            (placed.iter().all(|p| d.clear_of(p, gap)) && accept(&d)).then_some(d)
        })
    }
}

/// The TOML source of room `seed` (see the [module docs](self)).
pub fn room_toml(seed: u64) -> String {
    let mut draw = Draw(SplitMix64::new(mix64(seed ^ 0x524F_4F4D_5345_4544)));
    let half = (
        draw.uniform(WIDTH_RANGE.0 / 2.0, WIDTH_RANGE.1 / 2.0),
        draw.uniform(HEIGHT_RANGE.0 / 2.0, HEIGHT_RANGE.1 / 2.0),
    );
    let mut src = format!(
        "# A seeded random room (modrc_sim::rooms, seed {seed}).\nname = \"{ROOM_PREFIX}{seed}\"\n\
         description = \"seeded random room {seed}\"\n\n\
         [border]\nmin = [{}, {}]\nmax = [{}, {}]\n",
        -half.0, -half.1, half.0, half.1
    );
    // The red object and the start first, so that they always find a place; then the obstacles,
    // each kept only if it fits (the start keeps half the gap, as the robot may start near a wall).
    let body = RobotSpec::EPUCK.body_radius;
    let corner = |r: f64| Disc { center: Vec2::new(-half.0 + r + ROOM_GAP, -half.1 + r + ROOM_GAP), r };
    let target = draw.place(TARGET_RADIUS, half, ROOM_GAP, &[], |_| true).unwrap_or(corner(TARGET_RADIUS));
    let far_from_target = |d: &Disc| {
        // `hypot`, not `length()`: the two can differ in the last bit, and every room's bits rest on it.
        let v = d.center - target.center;
        libm::hypot(v.x, v.y) >= MIN_START_TO_TARGET
    };
    let start = draw.place(body, half, ROOM_GAP / 2.0, &[target], far_from_target).unwrap_or(Disc {
        center: Vec2::new(
            -target.center.x.signum() * (half.0 - body - ROOM_GAP),
            -target.center.y.signum() * (half.1 - body - ROOM_GAP),
        ),
        r: body,
    });
    let _ = write!(
        src,
        "\n[[target]]\nname = \"red\"\nradius = {TARGET_RADIUS}\npositions = [[{}, {}]]\n",
        target.center.x, target.center.y
    );
    let mut placed = vec![target];
    let obstacles = OBSTACLES.0 + draw.0.next_u64() % (OBSTACLES.1 - OBSTACLES.0 + 1);
    // Each obstacle gets a few shapes to try, so that a crowded room still gets all of them.
    for i in 0..obstacles {
        for _ in 0..SHAPE_TRIES {
            let cylinder = draw.0.next_u64() % 3 == 0;
            let (shape, r) = if cylinder {
                let radius = draw.uniform(0.04, 0.10);
                (format!("radius = {radius}\n"), radius)
            } else {
                let (w, h) = (draw.uniform(MIN_BOX_SIDE, 0.35), draw.uniform(MIN_BOX_SIDE, 0.2));
                let angle = draw.uniform(0.0, std::f64::consts::PI);
                (format!("size = [{w}, {h}]\nangle = {angle}\n"), (w * w + h * h).sqrt() / 2.0)
            };
            if let Some(d) = draw.place(r, half, ROOM_GAP, &placed, |d| d.clear_of(&start, ROOM_GAP / 2.0)) {
                let _ = write!(
                    src,
                    "\n[[obstacle]]\nname = \"obstacle-{i}\"\ncenter = [{}, {}]\n{shape}",
                    d.center.x, d.center.y
                );
                placed.push(d);
                break;
            }
        }
    }
    let heading = draw.uniform(-std::f64::consts::PI, std::f64::consts::PI);
    let _ = write!(src, "\n[robot]\nposition = [{}, {}]\nheading = {heading}\n", start.center.x, start.center.y);
    src
}

/// Room `seed` as an arena (see the [module docs](self)).
pub fn room(seed: u64) -> Result<Arena, ArenaError> {
    Arena::from_toml_str(&room_toml(seed))
}

/// The seed of a room's name (`room-7` → 7), if it is one.
pub fn seed_of(name: &str) -> Option<u64> {
    name.strip_prefix(ROOM_PREFIX)?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::ObjectKind;

    #[test]
    fn a_room_is_a_pure_function_of_its_seed_and_seeds_differ() {
        assert_eq!(room_toml(7), room_toml(7));
        assert_eq!(room(7).unwrap(), room(7).unwrap());
        assert_ne!(room_toml(7), room_toml(8));
        assert_eq!(room(7).unwrap().name, "room-7");
        assert_eq!(seed_of("room-7"), Some(7));
        assert_eq!(seed_of("room-x"), None);
        assert_eq!(seed_of("oa-test"), None);
    }

    #[test]
    fn every_room_keeps_its_gaps_and_its_start_far_from_the_red_object() {
        let mut obstacles = 0;
        for seed in 0..300 {
            let a = room(seed).unwrap_or_else(|e| panic!("room {seed}: {e}"));
            let (lo, hi) = a.bounds();
            let solids: Vec<(Vec2, f64)> = a.objects.iter().map(|o| (o.center, o.shape.bounding_radius())).collect();
            assert_eq!(a.objects.len(), 1 + a.objects.iter().filter(|o| o.kind == ObjectKind::Obstacle).count());
            assert!(solids.len() >= 3, "room {seed}: {} solids", solids.len());
            obstacles += solids.len() - 1;
            for (i, &(c, r)) in solids.iter().enumerate() {
                let wall = (c.x - lo.x).min(hi.x - c.x).min(c.y - lo.y).min(hi.y - c.y) - r;
                assert!(wall >= ROOM_GAP - 1e-9, "room {seed}: solid {i} is {wall} m from the border");
                for &(d, s) in &solids[i + 1..] {
                    assert!((c - d).length() - r - s >= ROOM_GAP - 1e-9, "room {seed}: solids too close");
                }
            }
            let red = a.objects.iter().find(|o| o.kind == ObjectKind::Target).expect("a red object");
            assert!((red.center - a.start.position).length() >= MIN_START_TO_TARGET, "room {seed}: start too near");
            let body = RobotSpec::EPUCK.body_radius;
            assert!(!a.initial_world().overlaps(a.start.position, body + ROOM_GAP / 2.0 - 1e-9, 0.0), "room {seed}");
        }
        // 3–5 drawn, 4 on average; few are left out.
        assert!(obstacles >= 300 * 38 / 10, "{obstacles} obstacles in 300 rooms");
    }

    #[test]
    fn a_rooms_source_is_an_arena_file_that_loads_back_to_the_same_room() {
        let dir = std::env::temp_dir().join(format!("modrc-room-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("room.toml");
        std::fs::write(&path, room_toml(3)).unwrap();
        assert_eq!(Arena::from_file(&path).unwrap(), room(3).unwrap());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
