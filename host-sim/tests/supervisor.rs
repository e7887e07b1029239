//! The supervisor's script: red periods, catches moving targets along their route, scripted
//! events at given steps, and placements deferred while the robot is in the way.

use modrc_core::teacher::RedSeeker;
use modrc_core::WheelSpeeds;
use modrc_sim::geometry::Vec2;
use modrc_sim::trace::EventKind;
use modrc_sim::{builtin, Arena, Simulation};

#[test]
fn hierarchy_red_period_starts_and_ends_on_schedule() {
    let arena = builtin::arena("hierarchy").unwrap();
    let red = arena.objects.iter().position(|o| o.name == "red").unwrap();
    let mut sim = Simulation::new(&arena, 1);
    let mut events = Vec::new();
    for k in 0..2000u64 {
        let present = sim.world().objects()[red].present;
        assert_eq!(present, (1164..1880).contains(&k), "step {k}");
        events.extend(sim.step(WheelSpeeds::STOP).events);
    }
    let kinds: Vec<_> = events.iter().map(|e| (e.step, e.kind.clone())).collect();
    assert_eq!(
        kinds,
        vec![
            (1163, EventKind::Placed { object: "red".into(), position: Vec2::new(0.4, 0.3) }),
            (1879, EventKind::Removed { object: "red".into() }),
        ]
    );
}

#[test]
fn gs_training_target_alternates_between_a_and_b() {
    let arena = builtin::arena("gs-train").unwrap();
    let route = arena.routes[0].positions.clone();
    let trace = Simulation::new(&arena, 1).run(&mut RedSeeker::default(), 2000).unwrap();
    let mut expected = 0;
    for e in trace.events() {
        match &e.kind {
            EventKind::Catch { position, .. } => {
                assert_eq!(*position, route[expected % 2]);
                expected += 1;
            }
            EventKind::Placed { position, .. } => assert_eq!(*position, route[expected % 2]),
            other => panic!("unexpected event {other:?}"),
        }
    }
    assert!(expected >= 6, "{expected} catches");
}

const ROOM: &str = "name = \"room\"\n[robot]\nposition = [0.0, 0.0]\n[border]\nmin = [-1.0, -1.0]\nmax = [1.0, 1.0]\n";

#[test]
fn scripted_events_happen_at_their_step_and_a_last_catch_removes_the_target() {
    let arena = Arena::from_toml_str(&format!(
        "{ROOM}[[obstacle]]\nname = \"box\"\ncenter = [0.5, 0.5]\nsize = [0.1, 0.1]\n\
         [[event]]\nstep = 10\nobject = \"box\"\naction = \"move\"\nto = [-0.5, 0.5]\n\
         [[event]]\nstep = 20\nobject = \"box\"\naction = \"remove\"\n\
         [[target]]\nname = \"t\"\nradius = 0.05\npositions = [[0.2, 0.0]]\n"
    ))
    .unwrap();
    let mut sim = Simulation::new(&arena, 0);
    let trace = sim.run(&mut RedSeeker::default(), 40).unwrap();
    let box_events: Vec<_> = trace
        .events()
        .filter(|e| !matches!(e.kind, EventKind::Catch { .. }))
        .map(|e| (e.step, e.kind.clone()))
        .collect();
    assert!(box_events.contains(&(9, EventKind::Placed { object: "box".into(), position: Vec2::new(-0.5, 0.5) })));
    assert!(box_events.contains(&(19, EventKind::Removed { object: "box".into() })));
    // The target starts within the catch distance: caught during step 0 and, with no further
    // position, removed for good.
    let catches: Vec<_> = trace.events().filter(|e| matches!(e.kind, EventKind::Catch { .. })).collect();
    assert_eq!(catches.len(), 1);
    assert_eq!(catches[0].step, 0);
    assert!(!sim.world().objects()[1].present);
}

#[test]
fn placements_onto_the_robot_wait_until_it_has_moved_away() {
    let arena = Arena::from_toml_str(&format!(
        "{ROOM}[[obstacle]]\nname = \"box\"\ncenter = [0.6, 0.6]\nsize = [0.1, 0.1]\n\
         [[event]]\nstep = 5\nobject = \"box\"\naction = \"place\"\nto = [0.0, 0.0]\n"
    ))
    .unwrap();
    let mut sim = Simulation::new(&arena, 0);
    let mut events = Vec::new();
    for _ in 0..10 {
        events.extend(sim.step(WheelSpeeds::STOP).events);
    }
    assert_eq!(events.len(), 1);
    assert_eq!(events[0].kind, EventKind::Deferred { object: "box".into() });
    assert_eq!(sim.world().objects()[0].center, Vec2::new(0.6, 0.6), "not moved onto the robot");
    // Drive away (backwards, along −x) until the spot is free; then it is placed.
    let mut placed_at = None;
    for _ in 0..400 {
        let r = sim.step(WheelSpeeds::new(-300.0, -300.0));
        if r.events.iter().any(|e| matches!(e.kind, EventKind::Placed { .. })) {
            placed_at = Some(sim.pose().position);
            break;
        }
    }
    let p = placed_at.expect("placed once the robot had left");
    assert!(sim.world().objects()[0].distance_to(p) >= 0.037 + 0.10 - 1e-9);
    assert_eq!(sim.world().objects()[0].center, Vec2::ZERO);
}

#[test]
fn step_0_events_are_reported_with_the_first_step() {
    let arena = Arena::from_toml_str(&format!(
        "{ROOM}[[obstacle]]\nname = \"box\"\ncenter = [0.6, 0.6]\nsize = [0.1, 0.1]\n\
         [[event]]\nstep = 0\nobject = \"box\"\naction = \"move\"\nto = [0.05, 0.0]\n"
    ))
    .unwrap();
    let mut sim = Simulation::new(&arena, 0);
    let first = sim.step(WheelSpeeds::STOP);
    assert_eq!(first.events.len(), 1);
    assert_eq!((first.events[0].step, &first.events[0].kind), (0, &EventKind::Deferred { object: "box".into() }));
    assert!(sim.step(WheelSpeeds::STOP).events.is_empty());
}
