//! The behaviours the paper reports, asserted: the OA teacher never collides, the GS teacher
//! catches the successive targets of the Fig. 5b test, the vector method stalls in the risky
//! configuration of Fig. 10b — and the geometry that makes these possible is consistent.

use modrc_core::teacher::{BraitenbergAvoidance, RedSeeker, RedSeekerParams};
use modrc_core::vector_method::VectorMethod;
use modrc_core::{Controller, WheelSpeeds};
use modrc_sim::geometry::Vec2;
use modrc_sim::metrics::{self, Motion};
use modrc_sim::trace::EventKind;
use modrc_sim::world::{ObjectKind, Shape};
use modrc_sim::{builtin, Arena, Pose, Simulation};

const PAPER_STEPS: usize = 4000;

#[test]
fn oa_teacher_never_collides_in_any_builtin_arena() {
    for name in builtin::names() {
        let arena = builtin::arena(name).unwrap();
        // Only the OA training room depends on the seed (its cube's random moves): try many there.
        let seeds = if arena.shuffles.is_empty() { 1..2 } else { 0..20 };
        for seed in seeds {
            let trace = Simulation::new(&arena, seed).run(&mut BraitenbergAvoidance::default(), PAPER_STEPS).unwrap();
            let collisions: Vec<_> = trace.collisions().collect();
            assert!(collisions.is_empty(), "{name} seed {seed}: {collisions:?}");
            // And it explores rather than freezing.
            assert!(metrics::distance_travelled(&trace) > 4.0, "{name}: {} m", metrics::distance_travelled(&trace));
            let m = metrics::motion_summary(&trace, 0.064);
            // It never freezes; it may turn on the spot for a while when the cube boxes it in.
            assert_eq!(m.stalled_steps, 0, "{name} seed {seed}: {m:?}");
            assert!(m.spinning_steps < PAPER_STEPS / 10 && m.longest_spin < 300, "{name} seed {seed}: {m:?}");
        }
    }
}

#[test]
fn oa_training_cube_really_moves() {
    let arena = builtin::arena("oa-train").unwrap();
    let trace = Simulation::new(&arena, 5).run(&mut BraitenbergAvoidance::default(), PAPER_STEPS).unwrap();
    let moves =
        trace.events().filter(|e| matches!(&e.kind, EventKind::Placed { object, .. } if object == "cube")).count();
    assert!(moves >= 6, "the cube moved {moves} times in 4000 steps");
}

#[test]
fn gs_teacher_catches_the_four_successive_targets_of_the_test() {
    let arena = builtin::arena("gs-test").unwrap();
    let trace = Simulation::new(&arena, 1).run(&mut RedSeeker::default(), PAPER_STEPS).unwrap();
    let positions: Vec<Vec2> = trace
        .events()
        .filter_map(|e| match e.kind {
            EventKind::Catch { position, .. } => Some(position),
            _ => None,
        })
        .collect();
    let route = &arena.routes[0].positions;
    assert!(positions.len() >= 4, "only {} catches", positions.len());
    for (k, p) in positions.iter().enumerate() {
        assert_eq!(*p, route[k % 4], "catch {k} at the wrong position");
    }
}

#[test]
fn gs_teacher_catches_in_training_and_stops_when_close() {
    let arena = builtin::arena("gs-train").unwrap();
    let trace = Simulation::new(&arena, 1).run(&mut RedSeeker::default(), 1500).unwrap();
    assert!(metrics::catches(&trace).len() >= 4);
    // With no catch distance at all the target never moves: the teacher must stop short of it.
    let mut arena = arena;
    arena.catch_distance = 1e-6;
    let mut sim = Simulation::new(&arena, 1);
    let trace = sim.run(&mut RedSeeker::default(), 1500).unwrap();
    assert_eq!(metrics::collision_count(&trace), 0);
    assert_eq!(trace.steps.last().unwrap().speeds, WheelSpeeds::STOP);
}

#[test]
fn vector_method_over_the_teachers_stalls_in_the_risky_configuration() {
    let arena = builtin::arena("risky").unwrap();
    let mut vm = VectorMethod::new(BraitenbergAvoidance::default(), RedSeeker::default());
    let trace = Simulation::new(&arena, 1).run(&mut vm, PAPER_STEPS).unwrap();
    let m = metrics::motion_summary(&trace, 0.064);
    assert!(metrics::catches(&trace).is_empty(), "the vector method must not reach the target");
    assert!(m.stalled_steps > PAPER_STEPS / 2 && m.first_stall.is_some(), "{m:?}");
    // In the stall the two behaviours' commands cancel: OA reverses, GS drives forward.
    let last = &trace.steps.last().unwrap();
    let obs = modrc_core::Observation { distances: last.distances, camera: last.camera };
    let oa = BraitenbergAvoidance::default().control(&obs).unwrap();
    let gs = RedSeeker::default().control(&obs).unwrap();
    assert!(oa.left + oa.right < -300.0 && gs.left + gs.right > 300.0, "oa {oa:?} gs {gs:?}");
    // GS alone gets in (the target is reachable), so the stall is the combination's fault.
    let trace = Simulation::new(&arena, 1).run(&mut RedSeeker::default(), PAPER_STEPS).unwrap();
    assert_eq!(metrics::catches(&trace).len(), 1);
}

#[test]
fn spinning_is_told_apart_from_stalling() {
    // GS alone in scenario 2 cannot see the target behind obstacle A: it turns in place forever.
    let arena = builtin::arena("scenario2").unwrap();
    let trace = Simulation::new(&arena, 1).run(&mut RedSeeker::default(), 600).unwrap();
    let m = metrics::motion_summary(&trace, 0.064);
    assert_eq!(m.stalled_steps, 0);
    assert_eq!(m.spinning_steps, 600 - m.window_steps + 1);
    // A robot that does nothing is stalled from the first full window on.
    let mut sim = Simulation::new(&arena, 1);
    let flags: Vec<_> = (0..300).map(|_| sim.step(WheelSpeeds::STOP)).collect();
    let trace = modrc_sim::Trace { steps: flags, final_pose: sim.pose(), ..Default::default() };
    let c = metrics::classify(&trace, 157);
    assert!(c[..156].iter().all(Option::is_none));
    assert!(c[156..].iter().all(|m| *m == Some(Motion::Stalled)));
}

/// The farthest robot-centre-to-target-surface distance at which the GS teacher stops, found by
/// rendering the target from a sweep of distances and bearings within the field of view.
fn farthest_stop(shape: Shape) -> f64 {
    let params = RedSeekerParams::DEFAULT;
    let mut farthest: f64 = 0.0;
    for step in 0..120 {
        let d = 0.05 + 0.005 * f64::from(step); // centre to target centre
        for b in -10..=10 {
            let bearing = f64::from(b) * 0.02;
            let center = Vec2::new(d * bearing.cos(), d * bearing.sin());
            let body = match shape {
                Shape::Cylinder { radius } => format!("radius = {radius}"),
                Shape::Box { size, angle } => format!("size = [{}, {}]\nangle = {angle}", size.x, size.y),
            };
            let Ok(arena) = Arena::from_toml_str(&format!(
                "name = \"probe\"\n[robot]\nposition = [0.0, 0.0]\n[border]\nmin = [-2.0, -2.0]\nmax = [2.0, 2.0]\n\
                 [[target]]\n{body}\npositions = [[{}, {}]]\n",
                center.x, center.y
            )) else {
                continue; // the robot would start inside the target
            };
            let mut sim = Simulation::new(&arena, 0);
            let lit = sim.observe().camera.iter().filter(|&&c| c >= 0.5).count();
            if lit >= params.stop_blocks {
                farthest = farthest.max(arena.objects[0].distance_to(Vec2::ZERO));
            }
        }
    }
    farthest
}

#[test]
fn gs_stopping_distance_lies_inside_the_catch_distance() {
    for name in builtin::names() {
        let arena = builtin::arena(name).unwrap();
        for o in arena.objects.iter().filter(|o| o.kind == ObjectKind::Target) {
            let stop = farthest_stop(o.shape);
            assert!(stop > 0.05, "{name}: the teacher never stops");
            assert!(
                stop < arena.catch_distance,
                "{name}: stops at {stop:.3} m, catch at {:.3} m",
                arena.catch_distance
            );
        }
    }
}

#[test]
fn every_target_lights_a_block_from_anywhere_in_its_arena() {
    for name in builtin::names() {
        let arena = builtin::arena(name).unwrap();
        let (lo, hi) = arena.bounds();
        for route in &arena.routes {
            for &target in &route.positions {
                let mut a = arena.clone();
                for (i, o) in a.objects.iter_mut().enumerate() {
                    o.present = i == route.object || o.kind == ObjectKind::Obstacle && o.present;
                }
                a.objects[route.object].center = target;
                a.events.clear();
                a.shuffles.clear();
                let world = a.initial_world();
                let mut checked = 0;
                for ix in 0..=16 {
                    for iy in 0..=16 {
                        let p = Vec2::new(
                            lo.x + (hi.x - lo.x) * f64::from(ix) / 16.0,
                            lo.y + (hi.y - lo.y) * f64::from(iy) / 16.0,
                        );
                        if world.overlaps(p, 0.04, 0.0) {
                            continue;
                        }
                        let to = target - p;
                        let heading = to.y.atan2(to.x);
                        let eye = p + Vec2::from_angle(heading) * 0.03;
                        // Only where the target's centre is in plain view.
                        let dir = target - eye;
                        let hit = world.cast(eye, dir * (1.0 / dir.length()), 10.0);
                        if hit.map(|h| h.solid) != Some(modrc_sim::world::Solid::Object(route.object)) {
                            continue;
                        }
                        // Facing it, and with it half a block off-centre either way.
                        for offset in [0.0, 0.108, -0.108] {
                            a.start = Pose::new(p.x, p.y, heading + offset);
                            let lit = Simulation::new(&a, 0).observe().camera.iter().filter(|&&c| c >= 0.5).count();
                            assert!(lit >= 1, "{name}: target at {target:?} invisible from {p:?} (offset {offset})");
                            checked += 1;
                        }
                    }
                }
                assert!(checked > 30, "{name}: only {checked} views checked");
            }
        }
    }
}

#[test]
fn oa_teacher_reverses_before_a_frontal_wall() {
    // Facing a wall squarely at a range of gaps (robot surface to wall): the teacher's forward
    // command must be negative when close, and cruising when far.
    let mut reverse_from: f64 = 0.0;
    let mut cleared = false;
    for mm in (1..=401).step_by(5) {
        let gap = f64::from(mm) / 1000.0;
        let x = 0.3 - 0.037 - gap;
        let arena = Arena::from_toml_str(&format!(
            "name = \"wall\"\n[robot]\nposition = [{x}, 0.0]\n[[wall]]\nfrom = [0.3, -2.0]\nto = [0.3, 2.0]\n"
        ))
        .unwrap();
        let s = BraitenbergAvoidance::default().control(&Simulation::new(&arena, 0).observe()).unwrap();
        let forward = (s.left + s.right) / 2.0;
        if forward < 0.0 {
            assert!(!cleared, "reverses again at {gap} m after cruising closer in");
            reverse_from = gap;
        } else {
            cleared = true;
        }
        if gap >= 0.35 {
            assert_eq!(forward, 250.0, "cruising at {gap} m");
        }
    }
    assert!(reverse_from >= 0.10, "reverses only within {reverse_from:.3} m of a frontal wall");
}
