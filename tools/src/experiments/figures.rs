//! Turns arenas and episodes into the paper's kinds of figure ([`crate::plot`]): top views with
//! walls, obstacles, numbered target positions and trajectories (start marked with a square), and
//! Fig. 9's reservoir states and x/y coordinates with the switching moments as vertical lines.

use modrc_sim::trace::EventKind;
use modrc_sim::world::{ObjectKind, Shape};
use modrc_sim::Arena;

use super::closed_loop::{Behaviour, Episode};
use crate::plot::{Panel, Scene, Series, Shade, TargetMark, TimeSeries, Trajectory};

/// Walls, obstacles and every position each target takes (numbered 1, 2, … in route order).
pub fn arena_scene(arena: &Arena, title: &str) -> Scene {
    let walls = arena.walls.iter().map(|w| ((w.a.x, w.a.y), (w.b.x, w.b.y))).collect();
    let mut obstacles = Vec::new();
    for o in arena.objects.iter().filter(|o| o.kind == ObjectKind::Obstacle) {
        let poly = match o.shape {
            Shape::Box { size, angle } => {
                modrc_sim::geometry::rectangle_corners(o.center, size, angle).iter().map(|c| (c.x, c.y)).collect()
            }
            Shape::Cylinder { radius } => (0..24)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 24.0;
                    (o.center.x + radius * libm::cos(a), o.center.y + radius * libm::sin(a))
                })
                .collect(),
        };
        // Short names (the paper's "A") are drawn; descriptive ones would clutter the figure.
        let label = if o.name.len() <= 2 { o.name.clone() } else { String::new() };
        obstacles.push((poly, label));
    }
    let mut targets = Vec::new();
    for route in &arena.routes {
        let half = arena.objects.get(route.object).map_or(0.05, |o| o.shape.bounding_radius() * 0.8);
        let numbered = route.positions.len() > 1;
        for (i, p) in route.positions.iter().enumerate() {
            targets.push(TargetMark {
                position: (p.x, p.y),
                half_size: half,
                label: if numbered { (i + 1).to_string() } else { "1".into() },
            });
        }
    }
    Scene { title: title.to_string(), walls, obstacles, targets, trajectories: Vec::new(), crosses: Vec::new() }
}

/// The episode's path as one trajectory.
pub fn trajectory(episode: &Episode, shade: Shade, label: &str) -> Trajectory {
    Trajectory {
        points: episode.trace.poses().map(|p| (p.position.x, p.position.y)).collect(),
        shade,
        label: label.to_string(),
        mark_start: true,
    }
}

/// The hierarchy's path split where the S&CM's behaviour changes: black where it followed OA,
/// gray where it followed GS (Fig. 8's convention).
pub fn behaviour_trajectories(episode: &Episode) -> Vec<Trajectory> {
    let poses: Vec<(f64, f64)> = episode.trace.poses().map(|p| (p.position.x, p.position.y)).collect();
    let mut out: Vec<Trajectory> = Vec::new();
    let mut labelled = [false, false];
    for (k, probe) in episode.probes.iter().enumerate() {
        let (shade, idx, name) = match probe.behaviour {
            Behaviour::ObstacleAvoidance => (Shade::Black, 0, "OA behaviour"),
            Behaviour::GoalSeeking => (Shade::Gray, 1, "GS behaviour"),
        };
        let segment = [poses[k], poses.get(k + 1).copied().unwrap_or(poses[k])];
        match out.last_mut() {
            Some(t) if t.shade == shade => t.points.push(segment[1]),
            _ => {
                let label = if labelled[idx] { String::new() } else { name.to_string() };
                labelled[idx] = true;
                out.push(Trajectory { points: segment.to_vec(), shade, label, mark_start: false });
            }
        }
    }
    if let Some(first) = out.first_mut() {
        first.mark_start = true;
    }
    out
}

/// Collision places of an episode.
pub fn collision_points(episode: &Episode) -> Vec<(f64, f64)> {
    episode.trace.collisions().map(|c| (c.position.x, c.position.y)).collect()
}

/// Times (seconds) of the supervisor's events that switch the task: a target placed, caught,
/// or removed.
pub fn switching_moments(episode: &Episode) -> Vec<f64> {
    let mut out: Vec<f64> = episode
        .trace
        .events()
        .filter(|e| matches!(e.kind, EventKind::Placed { .. } | EventKind::Removed { .. } | EventKind::Catch { .. }))
        .map(|e| e.time)
        .collect();
    out.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    out
}

/// Fig. 9: (a) three S&CM reservoir states, (b) the x and y coordinates, with the switching
/// moments, against time in seconds.
pub fn fig9_series(episode: &Episode, title: &str) -> TimeSeries {
    let dt = episode.control_step_s;
    let count = episode.probes.first().map_or(0, |p| p.states.len());
    let shades = [Shade::Black, Shade::Gray, Shade::Blue];
    let states = (0..count)
        .map(|i| Series {
            label: format!("state {}", i + 1),
            shade: shades[i % shades.len()],
            points: episode.probes.iter().enumerate().map(|(k, p)| (k as f64 * dt, f64::from(p.states[i]))).collect(),
        })
        .collect();
    let steps = &episode.trace.steps;
    let coords = vec![
        Series {
            label: "x".into(),
            shade: Shade::Black,
            points: steps.iter().map(|s| (s.time, s.pose.position.x)).collect(),
        },
        Series {
            label: "y (the paper's z)".into(),
            shade: Shade::Gray,
            points: steps.iter().map(|s| (s.time, s.pose.position.y)).collect(),
        },
    ];
    TimeSeries {
        title: title.to_string(),
        x_label: "time (s)".into(),
        panels: vec![
            Panel { y_label: "S&CM state".into(), series: states },
            Panel { y_label: "position (m)".into(), series: coords },
        ],
        markers: switching_moments(episode),
    }
}
