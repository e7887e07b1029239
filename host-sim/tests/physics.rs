//! Kinematics against the closed-form arc, distance sensors against hand-computed geometry, and
//! the camera against known bearings.

use modrc_core::teacher::RedSeeker;
use modrc_core::{Controller, WheelSpeeds};
use modrc_sim::geometry::Vec2;
use modrc_sim::sensors::{CameraSpec, DistanceSensorSpec};
use modrc_sim::{Arena, Pose, RobotSpec, Simulation};

fn arena(body: &str) -> Arena {
    Arena::from_toml_str(&format!("name = \"t\"\n{body}")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn constant_wheel_speeds_follow_the_closed_form_arc() {
    let a = arena("[robot]\nposition = [0.1, -0.2]\nheading = 0.3\n");
    let spec = RobotSpec::EPUCK;
    for (left, right) in [(120.0f32, 260.0f32), (300.0, -100.0), (-200.0, -200.0), (50.0, 50.0)] {
        let mut sim = Simulation::new(&a, 0);
        let (v, w) = spec.body_velocity(f64::from(left), f64::from(right));
        for n in 1..=400u32 {
            sim.step(WheelSpeeds::new(left, right));
            let t = f64::from(n) * spec.control_step;
            let (x, y, th) = if w == 0.0 {
                (0.1 + v * t * 0.3f64.cos(), -0.2 + v * t * 0.3f64.sin(), 0.3)
            } else {
                let r = v / w;
                (
                    0.1 + r * ((0.3 + w * t).sin() - 0.3f64.sin()),
                    -0.2 - r * ((0.3 + w * t).cos() - 0.3f64.cos()),
                    0.3 + w * t,
                )
            };
            let p = sim.pose();
            assert!(
                (p.position.x - x).abs() < 1e-9 && (p.position.y - y).abs() < 1e-9,
                "step {n}: {p:?} vs ({x}, {y})"
            );
            let dth = modrc_sim::geometry::wrap_angle(p.heading - th);
            assert!(dth.abs() < 1e-9, "heading at step {n}");
        }
    }
}

#[test]
fn speeds_beyond_the_limit_are_clamped() {
    let a = arena("[robot]\nposition = [0.0, 0.0]\n");
    let mut sim = Simulation::new(&a, 0);
    let r = sim.step(WheelSpeeds::new(1000.0, -1000.0));
    assert_eq!(r.speeds, WheelSpeeds::new(300.0, -300.0));
}

/// Hand geometry: a long wall along x = 0.5; rays start on the body surface.
fn expected(origin_angle: f64, heading: f64) -> f64 {
    let r = RobotSpec::EPUCK.body_radius;
    let a = heading + origin_angle;
    let start_x = r * a.cos();
    let d = (0.5 - start_x) / a.cos();
    DistanceSensorSpec::PAPER.value(Some(d))
}

#[test]
fn distance_values_match_hand_computed_geometry() {
    use std::f64::consts::FRAC_PI_4;
    for heading in [0.0, 0.5, -0.3] {
        let a = arena(&format!(
            "[robot]\nposition = [0.0, 0.0]\nheading = {heading}\n[[wall]]\nfrom = [0.5, -5.0]\nto = [0.5, 5.0]\n"
        ));
        let obs = Simulation::new(&a, 0).observe();
        for i in 0..8 {
            let bearing = i as f64 * FRAC_PI_4;
            let dir = (heading + bearing).cos();
            let want = if dir > 1e-9 { expected(bearing, heading) } else { 0.0 };
            assert!(
                (f64::from(obs.distances[i]) - want).abs() < 1e-3,
                "heading {heading}, sensor {i}: {} vs {want}",
                obs.distances[i]
            );
        }
        // Sensor 0 by hand for heading 0: the wall is 0.5 − 0.037 = 0.463 m from the surface.
        if heading == 0.0 {
            let by_hand = 255.0 * (0.80 - 0.463) / 0.76;
            assert!((f64::from(obs.distances[0]) - by_hand).abs() < 1e-3);
        }
    }
}

#[test]
fn distance_saturates_near_and_vanishes_far() {
    let near = arena("[robot]\nposition = [0.0, 0.0]\n[[wall]]\nfrom = [0.06, -1.0]\nto = [0.06, 1.0]\n");
    assert_eq!(Simulation::new(&near, 0).observe().distances[0], 255.0);
    let far = arena("[robot]\nposition = [0.0, 0.0]\n[[wall]]\nfrom = [0.9, -1.0]\nto = [0.9, 1.0]\n");
    assert_eq!(Simulation::new(&far, 0).observe().distances[0], 0.0);
}

/// A small red cylinder at bearing `bearing` (rad, + = left), 1 m from the camera.
fn red_at(bearing: f64, radius: f64) -> Simulation {
    let cam = CameraSpec::PAPER;
    let c = Vec2::new(cam.offset + bearing.cos(), bearing.sin());
    let a = arena(&format!(
        "[robot]\nposition = [0.0, 0.0]\n[border]\nmin = [-2.0, -2.0]\nmax = [2.0, 2.0]\n[[target]]\nradius = {radius}\npositions = [[{}, {}]]\n",
        c.x, c.y
    ));
    Simulation::new(&a, 0)
}

#[test]
fn a_red_object_at_a_known_bearing_lights_the_right_block() {
    let cam = CameraSpec::PAPER;
    for block in 0..8 {
        // The bearing of the block's middle (between its 8th column and the next, on the image plane).
        let middle = block * 15 + 7;
        let bearing = cam.column_bearing(middle);
        let mut sim = red_at(bearing, 0.02);
        let obs = sim.observe();
        let mut want = [0.0; 8];
        want[block] = 1.0;
        assert_eq!(obs.camera, want, "block {block}");
        // The pixels behind it: the middle column red, the block's neighbours' far columns not.
        let px = sim.camera_image().pixels[0];
        assert!(px[middle][0] > 150 && px[middle][1] < 50, "column {middle}: {:?}", px[middle]);
    }
}

#[test]
fn nothing_red_outside_the_field_of_view() {
    let half = CameraSpec::PAPER.field_of_view / 2.0;
    for bearing in [half + 0.1, -half - 0.1, std::f64::consts::PI] {
        assert_eq!(red_at(bearing, 0.03).observe().camera, [0.0; 8], "bearing {bearing}");
    }
}

#[test]
fn a_nearer_obstacle_hides_the_target() {
    let a = arena(
        "[robot]\nposition = [0.0, 0.0]\n[border]\nmin = [-2.0, -2.0]\nmax = [2.0, 2.0]\n\
         [[obstacle]]\ncenter = [0.5, 0.0]\nsize = [0.1, 0.4]\n[[target]]\nradius = 0.06\npositions = [[1.2, 0.0]]\n",
    );
    assert_eq!(Simulation::new(&a, 0).observe().camera, [0.0; 8]);
    // Without the obstacle the same target lights the two middle blocks.
    let b = arena("[robot]\nposition = [0.0, 0.0]\n[border]\nmin = [-2.0, -2.0]\nmax = [2.0, 2.0]\n[[target]]\nradius = 0.06\npositions = [[1.2, 0.0]]\n");
    assert_eq!(Simulation::new(&b, 0).observe().camera, [0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
}

#[test]
fn pose_is_where_the_arena_says() {
    let a = arena("[robot]\nposition = [0.25, -0.1]\nheading = 1.0\n");
    assert_eq!(Simulation::new(&a, 0).pose(), Pose::new(0.25, -0.1, 1.0));
    // The GS teacher, seeing nothing, spins in place: the centre does not move.
    let mut sim = Simulation::new(&a, 0);
    let mut gs = RedSeeker::default();
    for _ in 0..50 {
        let o = sim.observe();
        let s = gs.control(&o).unwrap();
        sim.step(s);
    }
    assert!((sim.pose().position - Vec2::new(0.25, -0.1)).length() < 1e-12);
}
