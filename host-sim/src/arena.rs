//! Arena files: a hand-editable TOML description of walls, obstacles, targets and scripted events,
//! validated into an [`Arena`] with errors that name the line and the problem.
//!
//! # Format
//!
//! Units are metres and radians; `[x, y]` pairs are positions in the arena plane (x right, y up,
//! heading 0 along +x, counter-clockwise positive). Steps count 64 ms control steps from 0.
//!
//! ```toml
//! name = "example"                  # required
//! description = "what it is for"    # optional
//! catch_distance = 0.20             # optional (default 0.20): robot centre to target surface, m
//!
//! [robot]                           # required: the start pose
//! position = [0.0, 0.0]
//! heading = 1.5708                  # optional, default 0
//!
//! [border]                          # optional: four walls around an axis-aligned rectangle
//! min = [-0.6, -0.6]
//! max = [0.6, 0.6]
//!
//! [[wall]]                          # any number of straight walls (zero thickness)
//! from = [0.0, 0.6]
//! to = [0.0, 0.2]
//!
//! [[obstacle]]                      # neutral grey; give `size` (a box) or `radius` (a cylinder)
//! name = "cube"                     # optional unless an event refers to it
//! center = [0.3, 0.3]
//! size = [0.1, 0.1]                 # full side lengths
//! angle = 0.0                       # optional rotation of a box
//! present = true                    # optional, default true
//!
//! [[target]]                        # red; `size` or `radius` as for obstacles
//! name = "red"
//! radius = 0.06
//! positions = [[0.4, 0.4], [-0.4, -0.4]]  # where it stands; it moves on to the next on each catch
//! cycle = true                      # optional: after the last position start again (default:
//!                                   # removed after its last catch)
//! appear_step = 0                   # optional, default 0
//! disappear_step = 2000             # optional, default never
//!
//! [[event]]                         # scripted: place/move ("to" required) or remove an object
//! step = 500
//! object = "cube"
//! action = "move"
//! to = [-0.3, 0.2]
//!
//! [[shuffle]]                       # move an object to random free spots at random moments
//! object = "cube"
//! every = [150, 400]                # steps between moves, uniform, inclusive
//! region_min = [-0.5, -0.5]
//! region_max = [0.5, 0.5]
//! clearance = 0.12                  # optional (default 0.12): free space kept around it and the robot body
//! ```
//!
//! Unknown keys are errors (a typo must not be silently ignored). Validation checks that every
//! size is positive, every number finite, names unique (including the default names
//! `obstacle-<i>` and `target-<i>` of unnamed ones, `i` counting from 0 in file order), references
//! known, walls non-degenerate, that the robot does not start inside anything, and, with a border,
//! that the start, every target position and every event destination lie inside it. A target
//! position or event destination must not overlap a *fixed* obstacle (present from step 0 and
//! never moved or removed by an event or shuffle), as the placement would wait for ever.
//! Obstacles may overlap each other: two boxes make an L.

use std::fmt;
use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::geometry::{Segment, Vec2};
use crate::robot::{Pose, RobotSpec};
use crate::world::{Object, ObjectKind, Shape, World};

/// Default catch distance: robot centre to target surface, metres.
pub const DEFAULT_CATCH_DISTANCE: f64 = 0.20;
/// Default clearance of a shuffled object, metres.
pub const DEFAULT_SHUFFLE_CLEARANCE: f64 = 0.12;

/// What is wrong with an arena description.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ArenaErrorKind {
    /// The file could not be read.
    Io(String),
    /// Not valid TOML, or a key missing, unknown or of the wrong type (toml's own message).
    Syntax(String),
    /// A length that must be positive is not.
    NotPositive {
        /// Which field.
        field: &'static str,
        /// The value found.
        value: f64,
    },
    /// A number that must be finite is NaN or infinite.
    NotFinite {
        /// Which field.
        field: &'static str,
    },
    /// Two objects have the same name.
    DuplicateName(String),
    /// An event or shuffle refers to an object that does not exist.
    UnknownObject(String),
    /// An event's action is not `place`, `move` or `remove`.
    UnknownAction(String),
    /// `place`/`move` without `to`, or `remove` with it.
    Destination {
        /// The action.
        action: String,
    },
    /// An object has both or neither of `size` and `radius`.
    ShapeChoice,
    /// A wall whose two ends coincide.
    DegenerateWall,
    /// A target without positions.
    NoPositions,
    /// A range whose minimum exceeds its maximum.
    BadRange {
        /// Which field.
        field: &'static str,
    },
    /// A border of zero (or negative) width or height.
    EmptyBorder,
    /// A shuffle's `every` starts at 0.
    ZeroInterval,
    /// A position that must lie inside the border does not.
    OutsideBorder {
        /// Which field.
        field: &'static str,
        /// The position.
        position: Vec2,
    },
    /// An object would be placed overlapping an obstacle that never moves.
    OverlapsFixedObstacle {
        /// Which field.
        field: &'static str,
        /// The position.
        position: Vec2,
        /// The obstacle's name.
        obstacle: String,
    },
    /// The robot's start overlaps a wall or object.
    RobotInsideSolid,
}

impl fmt::Display for ArenaErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "cannot read the arena file: {e}"),
            Self::Syntax(e) => write!(f, "{e}"),
            Self::NotPositive { field, value } => write!(f, "`{field}` must be positive, found {value}"),
            Self::NotFinite { field } => write!(f, "`{field}` must be a finite number"),
            Self::DuplicateName(n) => write!(f, "the name `{n}` is used by more than one object"),
            Self::UnknownObject(n) => write!(f, "no obstacle or target is called `{n}`"),
            Self::UnknownAction(a) => write!(f, "unknown action `{a}` (expected place, move or remove)"),
            Self::Destination { action } => match action.as_str() {
                "remove" => f.write_str("action `remove` takes no `to`"),
                _ => write!(f, "action `{action}` needs a destination `to = [x, y]`"),
            },
            Self::ShapeChoice => f.write_str("give exactly one of `size = [w, h]` (a box) or `radius` (a cylinder)"),
            Self::DegenerateWall => f.write_str("a wall's `from` and `to` must differ"),
            Self::NoPositions => f.write_str("a target needs at least one position in `positions`"),
            Self::BadRange { field } => write!(f, "`{field}`: the minimum must not exceed the maximum"),
            Self::EmptyBorder => f.write_str("the border must have positive width and height (`min` below `max`)"),
            Self::ZeroInterval => f.write_str("`every` must be at least 1 (steps between moves)"),
            Self::OutsideBorder { field, position } => {
                write!(f, "`{field}`: [{}, {}] lies outside the border", position.x, position.y)
            }
            Self::OverlapsFixedObstacle { field, position, obstacle } => write!(
                f,
                "`{field}`: an object at [{}, {}] would overlap obstacle `{obstacle}`, which never moves",
                position.x, position.y
            ),
            Self::RobotInsideSolid => f.write_str("the robot's start position overlaps a wall or object"),
        }
    }
}

/// An arena description error, with the 1-based line it concerns (when known).
#[derive(Clone, Debug, PartialEq)]
pub struct ArenaError {
    /// Line in the source, 1-based.
    pub line: Option<usize>,
    /// The problem.
    pub kind: ArenaErrorKind,
}

impl fmt::Display for ArenaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.kind),
            None => write!(f, "{}", self.kind),
        }
    }
}

impl std::error::Error for ArenaError {}

/// An action of a scripted event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Put the object at a position (making it present).
    Place(Vec2),
    /// Take the object out of the arena.
    Remove,
}

/// A scripted event: at `step`, apply `action` to object `object` (index into [`Arena::objects`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScriptedEvent {
    /// Step at which it takes effect (before that step's observation).
    pub step: u64,
    /// Index of the object.
    pub object: usize,
    /// What happens.
    pub action: Action,
}

/// A target's route: where it stands and what happens on a catch.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetRoute {
    /// Index of the target in [`Arena::objects`].
    pub object: usize,
    /// Positions, visited in order, one per catch.
    pub positions: Vec<Vec2>,
    /// Start again after the last position (else removed after its last catch).
    pub cycle: bool,
    /// First step at which it is present.
    pub appear_step: u64,
    /// Step at which it is removed for good, if any.
    pub disappear_step: Option<u64>,
}

/// An object moved to random free positions at random moments (seeded by the run's seed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shuffle {
    /// Index of the object.
    pub object: usize,
    /// Steps between moves, drawn uniformly from `min..=max`.
    pub every: (u64, u64),
    /// Lower-left corner of the region for its centre, metres.
    pub region_min: Vec2,
    /// Upper-right corner, metres.
    pub region_max: Vec2,
    /// Free space kept between it and the robot body and other solids, metres.
    pub clearance: f64,
}

/// A validated arena: geometry, start pose and script.
///
/// Fields are public for inspection and for deriving variants (another start pose, a different
/// catch distance); a modified arena is not validated again, so keep the start pose clear of
/// solids — the simulator's no-penetration promise starts from a valid pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Arena {
    /// Name (as in the file).
    pub name: String,
    /// Free-text description.
    pub description: String,
    /// The robot's start pose.
    pub start: Pose,
    /// Catch distance: robot centre to target surface, metres.
    pub catch_distance: f64,
    /// Walls.
    pub walls: Vec<Segment>,
    /// Obstacles then targets; `present` and `center` are their state at step 0.
    pub objects: Vec<Object>,
    /// One route per target.
    pub routes: Vec<TargetRoute>,
    /// Scripted events, in file order.
    pub events: Vec<ScriptedEvent>,
    /// Shuffled objects.
    pub shuffles: Vec<Shuffle>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArena {
    name: String,
    #[serde(default)]
    description: String,
    catch_distance: Option<Spanned<f64>>,
    robot: Spanned<RawRobot>,
    border: Option<Spanned<RawBorder>>,
    #[serde(default)]
    wall: Vec<Spanned<RawWall>>,
    #[serde(default)]
    obstacle: Vec<Spanned<RawObject>>,
    #[serde(default)]
    target: Vec<Spanned<RawTarget>>,
    #[serde(default)]
    event: Vec<Spanned<RawEvent>>,
    #[serde(default)]
    shuffle: Vec<Spanned<RawShuffle>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    position: Spanned<[f64; 2]>,
    heading: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBorder {
    min: Spanned<[f64; 2]>,
    max: Spanned<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWall {
    from: Spanned<[f64; 2]>,
    to: Spanned<[f64; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObject {
    name: Option<Spanned<String>>,
    center: Spanned<[f64; 2]>,
    size: Option<Spanned<[f64; 2]>>,
    radius: Option<Spanned<f64>>,
    angle: Option<Spanned<f64>>,
    present: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTarget {
    name: Option<Spanned<String>>,
    size: Option<Spanned<[f64; 2]>>,
    radius: Option<Spanned<f64>>,
    angle: Option<Spanned<f64>>,
    positions: Spanned<Vec<[f64; 2]>>,
    #[serde(default)]
    cycle: bool,
    #[serde(default)]
    appear_step: u64,
    disappear_step: Option<Spanned<u64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEvent {
    step: u64,
    object: Spanned<String>,
    action: Spanned<String>,
    to: Option<Spanned<[f64; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawShuffle {
    object: Spanned<String>,
    every: Spanned<[u64; 2]>,
    region_min: Spanned<[f64; 2]>,
    region_max: Spanned<[f64; 2]>,
    clearance: Option<Spanned<f64>>,
}

/// Maps byte offsets to 1-based lines.
struct Lines<'a>(&'a str);

impl Lines<'_> {
    fn line(&self, span: Range<usize>) -> usize {
        let end = span.start.min(self.0.len());
        self.0.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
    }

    fn err<T>(&self, span: Range<usize>, kind: ArenaErrorKind) -> Result<T, ArenaError> {
        Err(ArenaError { line: Some(self.line(span)), kind })
    }

    fn point(&self, p: &Spanned<[f64; 2]>, field: &'static str) -> Result<Vec2, ArenaError> {
        let [x, y] = *p.get_ref();
        if !x.is_finite() || !y.is_finite() {
            return self.err(p.span(), ArenaErrorKind::NotFinite { field });
        }
        Ok(Vec2::new(x, y))
    }

    fn finite(&self, v: &Spanned<f64>, field: &'static str) -> Result<f64, ArenaError> {
        let x = *v.get_ref();
        if !x.is_finite() {
            return self.err(v.span(), ArenaErrorKind::NotFinite { field });
        }
        Ok(x)
    }

    fn positive(&self, v: &Spanned<f64>, field: &'static str) -> Result<f64, ArenaError> {
        let x = self.finite(v, field)?;
        if x <= 0.0 {
            return self.err(v.span(), ArenaErrorKind::NotPositive { field, value: x });
        }
        Ok(x)
    }

    fn size(&self, v: &Spanned<[f64; 2]>, field: &'static str) -> Result<Vec2, ArenaError> {
        let p = self.point(v, field)?;
        for value in [p.x, p.y] {
            if value <= 0.0 {
                return self.err(v.span(), ArenaErrorKind::NotPositive { field, value });
            }
        }
        Ok(p)
    }

    fn shape(
        &self,
        whole: Range<usize>,
        size: &Option<Spanned<[f64; 2]>>,
        radius: &Option<Spanned<f64>>,
        angle: &Option<Spanned<f64>>,
    ) -> Result<Shape, ArenaError> {
        match (size, radius) {
            (Some(s), None) => {
                let angle = angle.as_ref().map(|a| self.finite(a, "angle")).transpose()?.unwrap_or(0.0);
                Ok(Shape::Box { size: self.size(s, "size")?, angle })
            }
            (None, Some(r)) => Ok(Shape::Cylinder { radius: self.positive(r, "radius")? }),
            _ => self.err(whole, ArenaErrorKind::ShapeChoice),
        }
    }
}

impl Arena {
    /// Parses and validates an arena from TOML text.
    pub fn from_toml_str(source: &str) -> Result<Self, ArenaError> {
        let raw: RawArena = toml::from_str(source).map_err(|e| ArenaError {
            line: e.span().map(|s| Lines(source).line(s)),
            kind: ArenaErrorKind::Syntax(e.message().trim().to_string()),
        })?;
        Self::validate(raw, &Lines(source))
    }

    /// Reads, parses and validates an arena file.
    pub fn from_file(path: &Path) -> Result<Self, ArenaError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| ArenaError { line: None, kind: ArenaErrorKind::Io(format!("{}: {e}", path.display())) })?;
        Self::from_toml_str(&text)
    }

    fn validate(raw: RawArena, l: &Lines<'_>) -> Result<Self, ArenaError> {
        let catch_distance = match &raw.catch_distance {
            Some(c) => l.positive(c, "catch_distance")?,
            None => DEFAULT_CATCH_DISTANCE,
        };
        let position = l.point(&raw.robot.get_ref().position, "position")?;
        let heading = raw.robot.get_ref().heading.as_ref().map(|h| l.finite(h, "heading")).transpose()?.unwrap_or(0.0);
        let start = Pose::new(position.x, position.y, heading);

        let mut walls = Vec::new();
        let mut border = None;
        if let Some(b) = &raw.border {
            let (lo, hi) = (l.point(&b.get_ref().min, "min")?, l.point(&b.get_ref().max, "max")?);
            if lo.x >= hi.x || lo.y >= hi.y {
                return l.err(b.span(), ArenaErrorKind::EmptyBorder);
            }
            border = Some((lo, hi));
            let c = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)];
            walls.extend((0..4).map(|k| Segment { a: c[k], b: c[(k + 1) % 4] }));
        }
        for w in &raw.wall {
            let (a, b) = (l.point(&w.get_ref().from, "from")?, l.point(&w.get_ref().to, "to")?);
            if a == b {
                return l.err(w.span(), ArenaErrorKind::DegenerateWall);
            }
            walls.push(Segment { a, b });
        }

        let mut objects: Vec<Object> = Vec::new();
        // A default name must be as unique as a chosen one (`obstacle-1` named, then unnamed 1).
        let add_name = |name: &Option<Spanned<String>>, whole: Range<usize>, fallback: String, objects: &[Object]| {
            let (n, span) = match name {
                Some(n) => (n.get_ref().clone(), n.span()),
                None => (fallback, whole),
            };
            if objects.iter().any(|o| o.name == n) {
                return l.err(span, ArenaErrorKind::DuplicateName(n));
            }
            Ok(n)
        };
        for (i, o) in raw.obstacle.iter().enumerate() {
            let r = o.get_ref();
            let name = add_name(&r.name, o.span(), format!("obstacle-{i}"), &objects)?;
            let shape = l.shape(o.span(), &r.size, &r.radius, &r.angle)?;
            let center = l.point(&r.center, "center")?;
            objects.push(Object {
                name,
                kind: ObjectKind::Obstacle,
                shape,
                center,
                present: r.present.unwrap_or(true),
            });
        }
        let mut routes = Vec::new();
        for (i, t) in raw.target.iter().enumerate() {
            let r = t.get_ref();
            let name = add_name(&r.name, t.span(), format!("target-{i}"), &objects)?;
            let shape = l.shape(t.span(), &r.size, &r.radius, &r.angle)?;
            if r.positions.get_ref().is_empty() {
                return l.err(r.positions.span(), ArenaErrorKind::NoPositions);
            }
            let mut positions = Vec::new();
            for &[x, y] in r.positions.get_ref() {
                if !x.is_finite() || !y.is_finite() {
                    return l.err(r.positions.span(), ArenaErrorKind::NotFinite { field: "positions" });
                }
                positions.push(Vec2::new(x, y));
            }
            let disappear_step = r.disappear_step.as_ref().map(|d| *d.get_ref());
            if let Some(d) = &r.disappear_step {
                if *d.get_ref() < r.appear_step {
                    return l.err(d.span(), ArenaErrorKind::BadRange { field: "appear_step..disappear_step" });
                }
            }
            routes.push(TargetRoute {
                object: objects.len(),
                positions: positions.clone(),
                cycle: r.cycle,
                appear_step: r.appear_step,
                disappear_step,
            });
            objects.push(Object {
                name,
                kind: ObjectKind::Target,
                shape,
                center: positions[0],
                present: r.appear_step == 0,
            });
        }
        let find = |name: &Spanned<String>| {
            objects
                .iter()
                .position(|o| o.name == *name.get_ref())
                .map_or_else(|| l.err(name.span(), ArenaErrorKind::UnknownObject(name.get_ref().clone())), Ok)
        };
        let mut events = Vec::new();
        let mut destination_spans = Vec::new();
        for e in &raw.event {
            let r = e.get_ref();
            let object = find(&r.object)?;
            let action = match (r.action.get_ref().as_str(), &r.to) {
                ("place" | "move", Some(to)) => Action::Place(l.point(to, "to")?),
                ("remove", None) => Action::Remove,
                ("place" | "move" | "remove", _) => {
                    return l.err(e.span(), ArenaErrorKind::Destination { action: r.action.get_ref().clone() })
                }
                (other, _) => return l.err(r.action.span(), ArenaErrorKind::UnknownAction(other.to_string())),
            };
            events.push(ScriptedEvent { step: r.step, object, action });
            destination_spans.push(r.to.as_ref().map(|t| t.span()));
        }
        let mut shuffles = Vec::new();
        for s in &raw.shuffle {
            let r = s.get_ref();
            let object = find(&r.object)?;
            let [lo, hi] = *r.every.get_ref();
            if lo == 0 {
                return l.err(r.every.span(), ArenaErrorKind::ZeroInterval);
            }
            if lo > hi {
                return l.err(r.every.span(), ArenaErrorKind::BadRange { field: "every" });
            }
            let (region_min, region_max) =
                (l.point(&r.region_min, "region_min")?, l.point(&r.region_max, "region_max")?);
            if region_min.x > region_max.x || region_min.y > region_max.y {
                return l.err(r.region_max.span(), ArenaErrorKind::BadRange { field: "region_min..region_max" });
            }
            let clearance = match &r.clearance {
                Some(c) => l.positive(c, "clearance")?,
                None => DEFAULT_SHUFFLE_CLEARANCE,
            };
            shuffles.push(Shuffle { object, every: (lo, hi), region_min, region_max, clearance });
        }

        let arena = Self {
            name: raw.name,
            description: raw.description,
            start,
            catch_distance,
            walls,
            objects,
            routes,
            events,
            shuffles,
        };
        let start_span = raw.robot.get_ref().position.span();
        if !arena.start_is_clear(RobotSpec::EPUCK.body_radius) {
            return l.err(start_span, ArenaErrorKind::RobotInsideSolid);
        }
        // Where things are put: inside the border, clear of obstacles that never move.
        let mut placements = vec![(start_span.clone(), "position", None, start.position)];
        for (route, t) in arena.routes.iter().zip(&raw.target) {
            let span = t.get_ref().positions.span();
            placements.extend(route.positions.iter().map(|&p| (span.clone(), "positions", Some(route.object), p)));
        }
        for (e, span) in arena.events.iter().zip(&destination_spans) {
            if let (Action::Place(p), Some(span)) = (e.action, span) {
                placements.push((span.clone(), "to", Some(e.object), p));
            }
        }
        let moved =
            |i: usize| arena.events.iter().any(|e| e.object == i) || arena.shuffles.iter().any(|s| s.object == i);
        for (span, field, object, p) in placements {
            if let Some((lo, hi)) = border {
                if !(lo.x < p.x && p.x < hi.x && lo.y < p.y && p.y < hi.y) {
                    return l.err(span, ArenaErrorKind::OutsideBorder { field, position: p });
                }
            }
            let Some(object) = object else { continue };
            let shape = arena.objects[object].shape;
            let fixed =
                |&(i, o): &(usize, &Object)| i != object && o.kind == ObjectKind::Obstacle && o.present && !moved(i);
            let mut candidates = arena.objects.iter().enumerate().filter(fixed);
            if let Some((_, o)) = candidates.find(|(_, o)| shape.overlaps(p, &o.shape, o.center)) {
                let obstacle = o.name.clone();
                return l.err(span, ArenaErrorKind::OverlapsFixedObstacle { field, position: p, obstacle });
            }
        }
        Ok(arena)
    }

    /// The world at step 0 (objects in their initial state).
    pub fn initial_world(&self) -> World {
        World::new(self.walls.clone(), self.objects.clone())
    }

    /// Whether a body of `body_radius` metres at the start overlaps no wall or object at step 0
    /// (parsing checks it for the e-puck; a simulation for its configured body).
    pub fn start_is_clear(&self, body_radius: f64) -> bool {
        !self.initial_world().overlaps(self.start.position, body_radius, crate::world::CONTACT_SLACK)
    }

    /// The axis-aligned bounding box of the walls and the start position, `(min, max)`, metres.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        let mut lo = self.start.position;
        let mut hi = lo;
        for w in &self.walls {
            for p in [w.a, w.b] {
                lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
                hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
            }
        }
        (lo, hi)
    }

    /// This arena with its only target standing at `position` (metres) for good: its route reduced
    /// to that one position, where the target also stands at step 0. `None` if the arena has no
    /// target route or more than one. The position is not checked against walls or obstacles.
    pub fn with_target_at(&self, position: Vec2) -> Option<Self> {
        let [route] = self.routes.as_slice() else {
            return None;
        };
        let mut arena = self.clone();
        arena.objects.get_mut(route.object)?.center = position;
        arena.routes[0].positions = vec![position];
        Some(arena)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_target_at_moves_the_only_target_at_the_start_and_on_its_route() {
        let scenario = crate::builtin::arena("scenario1").unwrap();
        let to = Vec2::new(0.0, -0.35);
        let moved = scenario.with_target_at(to).unwrap();
        let object = moved.routes[0].object;
        assert_eq!(moved.objects[object].center, to);
        assert_eq!(moved.routes[0].positions, vec![to]);
        assert_ne!(scenario.objects[object].center, to);
        assert_eq!(moved.walls, scenario.walls);
        assert!(Arena::from_toml_str(MINIMAL).unwrap().with_target_at(to).is_none());
        let target =
            |name: &str, x: f64| format!("[[target]]\nname = \"{name}\"\nradius = 0.05\npositions = [[{x}, 0.3]]\n");
        let two = Arena::from_toml_str(&format!("{MINIMAL}{}{}", target("a", -0.3), target("b", 0.3))).unwrap();
        assert_eq!(two.routes.len(), 2);
        assert!(two.with_target_at(to).is_none());
    }

    const MINIMAL: &str = r#"
name = "tiny"
[robot]
position = [0.0, 0.0]
[border]
min = [-0.5, -0.5]
max = [0.5, 0.5]
"#;

    #[test]
    fn minimal_arena_parses() {
        let a = Arena::from_toml_str(MINIMAL).unwrap();
        assert_eq!(a.walls.len(), 4);
        assert_eq!(a.catch_distance, DEFAULT_CATCH_DISTANCE);
        assert_eq!(a.bounds(), (Vec2::new(-0.5, -0.5), Vec2::new(0.5, 0.5)));
    }

    fn error_of(extra: &str) -> ArenaError {
        Arena::from_toml_str(&format!("{MINIMAL}{extra}")).unwrap_err()
    }

    #[test]
    fn negative_size_names_its_line() {
        let e = error_of("[[obstacle]]\ncenter = [0.3, 0.3]\nsize = [0.1, -0.2]\n");
        assert_eq!(e.line, Some(10));
        assert_eq!(e.kind, ArenaErrorKind::NotPositive { field: "size", value: -0.2 });
        assert_eq!(e.to_string(), "line 10: `size` must be positive, found -0.2");
    }

    #[test]
    fn syntax_errors_name_their_line() {
        let e = error_of("[[wall]]\nfrom = [0.0, zero]\nto = [1.0, 0.0]\n");
        assert_eq!(e.line, Some(9), "{e}");
        let e = error_of("[[wall]]\nfrom = [0.0, 0.1]\ntoo = [0.2, 0.2]\n");
        assert!(e.to_string().contains("line 10") && e.to_string().contains("too"), "{e}");
    }

    #[test]
    fn semantic_errors() {
        let e = error_of("[[event]]\nstep = 3\nobject = \"ghost\"\naction = \"remove\"\n");
        assert_eq!((e.line, e.kind), (Some(10), ArenaErrorKind::UnknownObject("ghost".into())));
        let e = error_of("[[obstacle]]\ncenter = [0.0, 0.0]\nradius = 0.05\n");
        assert_eq!(e.kind, ArenaErrorKind::RobotInsideSolid);
        assert_eq!(e.line, Some(4));
        let e = error_of("[[target]]\nradius = 0.05\npositions = []\n");
        assert_eq!((e.line, e.kind), (Some(10), ArenaErrorKind::NoPositions));
        let e = error_of("[[obstacle]]\ncenter = [0.3, 0.3]\nsize = [0.1, 0.1]\nradius = 0.1\n");
        assert_eq!((e.line, e.kind), (Some(8), ArenaErrorKind::ShapeChoice));
    }

    /// `MINIMAL` with the start moved to `start` and its border replaced by `border`.
    fn with(start: &str, border: &str) -> String {
        MINIMAL.replace("position = [0.0, 0.0]", start).replace("min = [-0.5, -0.5]\nmax = [0.5, 0.5]", border)
    }

    #[test]
    fn nan_and_infinity_are_not_numbers_here() {
        let e = error_of("[[obstacle]]\ncenter = [nan, 0.3]\nradius = 0.05\n");
        assert_eq!(e.to_string(), "line 9: `center` must be a finite number");
        let e = error_of("[[obstacle]]\ncenter = [0.3, 0.3]\nradius = inf\n");
        assert_eq!(e.to_string(), "line 10: `radius` must be a finite number");
        let e = error_of("[[target]]\nradius = 0.05\npositions = [[0.3, -inf]]\n");
        assert_eq!((e.line, e.kind), (Some(10), ArenaErrorKind::NotFinite { field: "positions" }));
        let e =
            Arena::from_toml_str(&with("position = [0.0, 0.0]\nheading = nan", "min = [-0.5, -0.5]\nmax = [0.5, 0.5]"))
                .unwrap_err();
        assert_eq!(e.to_string(), "line 5: `heading` must be a finite number");
    }

    #[test]
    fn ranges_say_what_is_wrong_with_them() {
        let e =
            Arena::from_toml_str(&with("position = [0.0, 0.0]", "min = [-0.5, 0.5]\nmax = [0.5, 0.5]")).unwrap_err();
        assert_eq!(e.to_string(), "line 5: the border must have positive width and height (`min` below `max`)");
        let shuffle = |every: &str| {
            error_of(&format!(
                "[[obstacle]]\nname = \"c\"\ncenter = [0.3, 0.3]\nradius = 0.05\n\
                 [[shuffle]]\nobject = \"c\"\nevery = {every}\nregion_min = [0.0, 0.0]\nregion_max = [0.4, 0.4]\n"
            ))
        };
        assert_eq!(shuffle("[0, 5]").to_string(), "line 14: `every` must be at least 1 (steps between moves)");
        assert_eq!(shuffle("[9, 5]").kind, ArenaErrorKind::BadRange { field: "every" });
    }

    #[test]
    fn default_names_are_as_unique_as_chosen_ones() {
        let named = "[[obstacle]]\nname = \"obstacle-1\"\ncenter = [0.3, 0.3]\nradius = 0.05\n";
        let unnamed = "[[obstacle]]\ncenter = [-0.3, 0.3]\nradius = 0.05\n";
        let e = error_of(&format!("{named}{unnamed}"));
        assert_eq!((e.line, e.kind), (Some(12), ArenaErrorKind::DuplicateName("obstacle-1".into())));
        // Unnamed first, then the same name chosen: the chosen name's line.
        let e = error_of(&format!("{unnamed}{unnamed}{named}"));
        assert_eq!((e.line, e.kind), (Some(15), ArenaErrorKind::DuplicateName("obstacle-1".into())));
        let a = Arena::from_toml_str(&format!("{MINIMAL}{unnamed}{named}")).unwrap();
        assert_eq!(a.objects.iter().map(|o| o.name.as_str()).collect::<Vec<_>>(), ["obstacle-0", "obstacle-1"]);
        let e = error_of("[[obstacle]]\nname = \"target-0\"\ncenter = [0.3, 0.3]\nradius = 0.05\n[[target]]\nradius = 0.05\npositions = [[-0.3, 0.3]]\n");
        assert_eq!((e.line, e.kind), (Some(12), ArenaErrorKind::DuplicateName("target-0".into())));
    }

    #[test]
    fn placements_must_lie_inside_the_border() {
        let e =
            Arena::from_toml_str(&with("position = [0.9, 0.0]", "min = [-0.5, -0.5]\nmax = [0.5, 0.5]")).unwrap_err();
        assert_eq!(e.to_string(), "line 4: `position`: [0.9, 0] lies outside the border");
        let e = error_of("[[target]]\nradius = 0.05\npositions = [[0.3, 0.3], [0.3, -0.6]]\n");
        assert_eq!(e.line, Some(10));
        assert_eq!(e.kind, ArenaErrorKind::OutsideBorder { field: "positions", position: Vec2::new(0.3, -0.6) });
        let e = error_of(
            "[[obstacle]]\nname = \"c\"\ncenter = [0.3, 0.3]\nradius = 0.05\n\
             [[event]]\nstep = 5\nobject = \"c\"\naction = \"move\"\nto = [-0.7, 0.0]\n",
        );
        assert_eq!(e.line, Some(16));
        assert_eq!(e.kind, ArenaErrorKind::OutsideBorder { field: "to", position: Vec2::new(-0.7, 0.0) });
        // Without a border, anywhere goes.
        let open =
            "name = \"open\"\n[robot]\nposition = [5.0, 0.0]\n[[target]]\nradius = 0.05\npositions = [[-9.0, 0.0]]\n";
        assert!(Arena::from_toml_str(open).is_ok());
    }

    #[test]
    fn placements_must_not_overlap_an_obstacle_that_never_moves() {
        let pillar = "[[obstacle]]\nname = \"pillar\"\ncenter = [0.3, 0.3]\nradius = 0.05\n";
        let target = "[[target]]\nradius = 0.05\npositions = [[-0.3, 0.3], [0.35, 0.3]]\n";
        let e = error_of(&format!("{pillar}{target}"));
        assert_eq!(e.line, Some(14));
        assert_eq!(
            e.to_string(),
            "line 14: `positions`: an object at [0.35, 0.3] would overlap obstacle `pillar`, which never moves"
        );
        // A pillar that an event removes (or one absent at step 0) is not fixed.
        let removed = "[[event]]\nstep = 50\nobject = \"pillar\"\naction = \"remove\"\n";
        assert!(Arena::from_toml_str(&format!("{MINIMAL}{pillar}{target}{removed}")).is_ok());
        let absent = pillar.replace("radius = 0.05\n", "radius = 0.05\npresent = false\n");
        assert!(Arena::from_toml_str(&format!("{MINIMAL}{absent}{target}")).is_ok());
        // An event destination on a fixed obstacle, and one clear of it.
        let cube = "[[obstacle]]\nname = \"cube\"\ncenter = [-0.3, -0.3]\nsize = [0.1, 0.1]\n";
        let onto = "[[event]]\nstep = 5\nobject = \"cube\"\naction = \"move\"\nto = [0.3, 0.38]\n";
        let e = error_of(&format!("{pillar}{cube}{onto}"));
        assert_eq!((e.line, e.to_string().contains("overlap obstacle `pillar`")), (Some(20), true), "{e}");
        let beside = onto.replace("0.38", "0.41");
        assert!(Arena::from_toml_str(&format!("{MINIMAL}{pillar}{cube}{beside}")).is_ok());
        // Obstacles may overlap each other (an L of two boxes).
        let l = "[[obstacle]]\ncenter = [0.3, -0.3]\nsize = [0.3, 0.05]\n[[obstacle]]\ncenter = [0.175, -0.2]\nsize = [0.05, 0.25]\n";
        assert!(Arena::from_toml_str(&format!("{MINIMAL}{l}")).is_ok());
    }
}
