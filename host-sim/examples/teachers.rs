//! Runs the two teachers and the vector method over them in every built-in arena and prints
//! collisions, catches, distance and stall/spin statistics.
//!
//! `cargo run --release -p modrc-sim --example teachers [steps] [seed]`

use modrc_core::teacher::{BraitenbergAvoidance, RedSeeker};
use modrc_core::vector_method::VectorMethod;
use modrc_core::Controller;
use modrc_sim::{builtin, metrics, Simulation};

fn report(name: &str, arena: &str, c: &mut dyn Controller, steps: usize, seed: u64) {
    let a = builtin::arena(arena).expect("built-in");
    let mut sim = Simulation::new(&a, seed);
    let trace = sim.run(c, steps).expect("teachers do not fail");
    let m = metrics::motion_summary(&trace, sim.config().robot.control_step);
    let catches = metrics::catches(&trace);
    println!(
        "{arena:10} {name:8} collisions {:3}  catches {:3} (first at step {:>5})  distance {:6.2} m  stalled {:5} (first {:>5})  spinning {:5}",
        metrics::collision_count(&trace),
        catches.len(),
        catches.first().map_or("-".to_string(), |c| c.step.to_string()),
        metrics::distance_travelled(&trace),
        m.stalled_steps,
        m.first_stall.map_or("-".to_string(), |s| s.to_string()),
        m.spinning_steps,
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let steps = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(4000);
    let seed = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    for arena in builtin::names() {
        report("OA", arena, &mut BraitenbergAvoidance::default(), steps, seed);
        report("GS", arena, &mut RedSeeker::default(), steps, seed);
        report(
            "vector",
            arena,
            &mut VectorMethod::new(BraitenbergAvoidance::default(), RedSeeker::default()),
            steps,
            seed,
        );
    }
}
