//! Invariants over many random arenas, seeds and controllers: the body never penetrates a solid;
//! runs are deterministic bit for bit; arena files with errors name the line and the problem.

use modrc_core::rng::SplitMix64;
use modrc_core::teacher::{BraitenbergAvoidance, RedSeeker};
use modrc_core::vector_method::VectorMethod;
use modrc_core::{ControlError, Controller, Observation, WheelSpeeds};
use modrc_sim::sensors::DistanceSensorSpec;
use modrc_sim::world::CONTACT_SLACK;
use modrc_sim::{builtin, Arena, SimConfig, Simulation, Trace};
use proptest::prelude::*;
use rand_core::RngCore;

/// Random wheel speeds, changed every few steps, from a seed.
struct Wander {
    rng: SplitMix64,
    current: WheelSpeeds,
    left_steps: u32,
}

impl Controller for Wander {
    fn control(&mut self, _: &Observation) -> Result<WheelSpeeds, ControlError> {
        if self.left_steps == 0 {
            let mut speed = || (self.rng.next_u32() % 801) as f32 - 400.0; // beyond the limit too
            self.current = WheelSpeeds::new(speed(), speed());
            self.left_steps = 1 + self.rng.next_u32() % 120;
        }
        self.left_steps -= 1;
        Ok(self.current)
    }
}

/// A random arena: a border, boxes (some rotated) and cylinders, a target, the robot in a free spot.
fn random_arena(seed: u64) -> Option<Arena> {
    let mut rng = SplitMix64::new(seed);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * f64::from(rng.next_u32()) / f64::from(u32::MAX);
    let (w, h) = (u(0.4, 1.0), u(0.3, 0.8));
    let mut s = format!("name = \"random\"\n[border]\nmin = [{}, {}]\nmax = [{w}, {h}]\n", -w, -h);
    let n = (u(0.0, 7.0)) as usize;
    for _ in 0..n {
        if u(0.0, 1.0) < 0.6 {
            s += &format!(
                "[[obstacle]]\ncenter = [{}, {}]\nsize = [{}, {}]\nangle = {}\n",
                u(-w, w),
                u(-h, h),
                u(0.02, 0.4),
                u(0.02, 0.4),
                u(-3.0, 3.0)
            );
        } else {
            s += &format!("[[obstacle]]\ncenter = [{}, {}]\nradius = {}\n", u(-w, w), u(-h, h), u(0.01, 0.15));
        }
    }
    // Start and target positions are drawn again until they are clear of everything.
    for _ in 0..20 {
        let start = format!("[robot]\nposition = [{}, {}]\nheading = {}\n", u(-w, w), u(-h, h), u(-3.2, 3.2));
        let target = format!(
            "[[target]]\nradius = 0.06\npositions = [[{}, {}], [{}, {}]]\ncycle = true\n",
            u(-w, w),
            u(-h, h),
            u(-w, w),
            u(-h, h)
        );
        if let Ok(a) = Arena::from_toml_str(&format!("{s}{start}{target}")) {
            return Some(a);
        }
    }
    None
}

#[test]
fn most_random_arenas_are_valid() {
    let valid = (0..200).filter(|&seed| random_arena(seed).is_some()).count();
    assert!(valid >= 180, "only {valid} of 200 random arenas are valid");
}

fn check_no_penetration(arena: &Arena, seed: u64, controller: &mut dyn Controller, steps: usize) -> usize {
    let mut contacts = 0;
    let mut sim = Simulation::new(arena, seed);
    let r = sim.config().robot.body_radius;
    for k in 0..steps {
        let obs = sim.observe();
        let speeds = controller.control(&obs).unwrap();
        contacts += usize::from(sim.step(speeds).contact);
        let p = sim.pose().position;
        let world = sim.world();
        if let Some((d, solid)) = world.clearance(p) {
            assert!(d >= r - CONTACT_SLACK, "step {k}: centre {p:?} is {d} m from {solid:?}, radius {r}");
        }
        assert!(!world.overlaps(p, r, CONTACT_SLACK), "step {k}: overlap at {p:?}");
    }
    contacts
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn the_body_never_penetrates_anything(arena_seed in any::<u64>(), run_seed in any::<u64>(), which in 0u8..4) {
        let Some(arena) = random_arena(arena_seed) else { return Ok(()); };
        let mut wander = Wander { rng: SplitMix64::new(run_seed), current: WheelSpeeds::STOP, left_steps: 0 };
        let mut oa = BraitenbergAvoidance::default();
        let mut gs = RedSeeker::default();
        let mut vm = VectorMethod::new(BraitenbergAvoidance::default(), RedSeeker::default());
        let c: &mut dyn Controller = match which { 0 => &mut wander, 1 => &mut oa, 2 => &mut gs, _ => &mut vm };
        check_no_penetration(&arena, run_seed, c, 400);
    }
}

#[test]
fn pushing_into_every_builtin_arena_never_penetrates() {
    for name in builtin::names() {
        let arena = builtin::arena(name).unwrap();
        let mut contacts = 0;
        for seed in 0..3 {
            let mut wander = Wander { rng: SplitMix64::new(seed), current: WheelSpeeds::STOP, left_steps: 0 };
            contacts += check_no_penetration(&arena, seed, &mut wander, 2000);
        }
        assert!(contacts > 50, "{name}: the wanderer touched something in only {contacts} steps");
    }
}

fn trace_bits(t: &Trace) -> Vec<u64> {
    let mut v = Vec::new();
    for s in &t.steps {
        v.extend([
            s.pose.position.x.to_bits(),
            s.pose.position.y.to_bits(),
            s.pose.heading.to_bits(),
            s.time.to_bits(),
        ]);
        v.extend(s.distances.iter().chain(&s.camera).map(|x| u64::from(x.to_bits())));
        v.extend([u64::from(s.speeds.left.to_bits()), u64::from(s.speeds.right.to_bits()), u64::from(s.contact)]);
        v.push(s.events.len() as u64);
        for e in &s.events {
            v.push(e.step);
            v.push(format!("{:?}", e.kind).len() as u64);
        }
    }
    v
}

/// 1500 steps of the vector method over the teachers, with sensor noise, in a built-in arena or
/// a seeded room (`room-<seed>`).
fn noisy_run(name: &str, seed: u64) -> Trace {
    let arena = match modrc_sim::rooms::seed_of(name) {
        Some(room) => modrc_sim::rooms::room(room).unwrap(),
        None => builtin::arena(name).unwrap(),
    };
    let config = SimConfig {
        sensors: DistanceSensorSpec { noise_std: 4.0, ..DistanceSensorSpec::PAPER },
        ..SimConfig::default()
    };
    let mut c = VectorMethod::new(BraitenbergAvoidance::default(), RedSeeker::default());
    Simulation::with_config(&arena, seed, config).unwrap().run(&mut c, 1500).unwrap()
}

#[test]
fn runs_are_bit_for_bit_deterministic() {
    for name in ["oa-train", "hierarchy"] {
        let (a, b) = (noisy_run(name, 11), noisy_run(name, 11));
        assert_eq!(trace_bits(&a), trace_bits(&b), "{name}");
        assert_eq!(a, b);
        // Another seed changes the noise (and, in oa-train, the cube's moves).
        assert_ne!(trace_bits(&a), trace_bits(&noisy_run(name, 12)), "{name}");
    }
}

/// FNV-1a 64 of a trace's bits.
fn trace_digest(t: &Trace) -> u64 {
    trace_bits(t)
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .fold(0xCBF2_9CE4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3))
}

/// The simulator's trigonometry, logarithm and `hypot` are the `libm` crate's, not the platform's,
/// so a seed's trajectory is the same bits everywhere. These digests pin three of them: on glibc,
/// std's `sin`/`tan`/`atan2`… differ from `libm`'s in 3–18 % of calls, and a run takes another path
/// within its first steps.
#[test]
fn trajectories_are_the_same_bits_on_every_platform() {
    let pinned =
        [("hierarchy", 0x77EF_1F7E_18D2_3FEA), ("oa-train", 0x6764_010C_5F05_2713), ("room-3", 0x9FD8_5DEE_437B_2C5C)];
    let got: Vec<(&str, u64)> = pinned.iter().map(|&(name, _)| (name, trace_digest(&noisy_run(name, 11)))).collect();
    assert_eq!(got, pinned, "a seed's trajectory changed bits");
}

#[test]
fn stepping_by_hand_equals_run() {
    let arena = builtin::arena("gs-train").unwrap();
    let ran = Simulation::new(&arena, 3).run(&mut RedSeeker::default(), 300).unwrap();
    let mut sim = Simulation::new(&arena, 3);
    let mut gs = RedSeeker::default();
    for row in &ran.steps {
        let obs = sim.observe();
        assert_eq!(sim.observe(), obs, "observing twice changes nothing");
        let rec = sim.step(gs.control(&obs).unwrap());
        assert_eq!(&rec, row);
    }
}

#[test]
fn arena_files_with_errors_name_the_line_and_problem() {
    let dir = std::env::temp_dir().join(format!("modrc-sim-arena-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("name = \"x\"\n[robot]\nposition = [0.0, 0.0]\n\n[[obstacle]]\ncenter = [0.5, 0.5]\nsize = [-0.1, 0.1]\n", 7, "`size` must be positive"),
        ("name = \"x\"\n[robot]\nposition = [0.0, 0.0]\n[[target]]\nradius = 0.0\npositions = [[0.5, 0.5]]\n", 5, "`radius` must be positive"),
        ("name = \"x\"\n[robot]\nposition = [0.0, 0.0]\nspeed = 3\n", 4, "speed"),
        ("name = \"x\"\n[robot]\nposition = [0.0, 0.0]\n[[event]]\nstep = 5\nobject = \"box\"\naction = \"remove\"\n", 6, "no obstacle or target is called `box`"),
        ("name = \"x\"\n[robot]\nposition = [0.0, 0.0]\n[[wall]]\nfrom = [1.0, 1.0]\nto = [1.0, 1.0]\n", 4, "must differ"),
        ("name = \"x\"\n[robot]\nposition = [0.0 0.0]\n", 3, ""),
        ("name = \"x\"\n[robot]\nposition = [0.0, 0.0]\n[[shuffle]]\nobject = \"c\"\nevery = [10, 5]\nregion_min = [0.0, 0.0]\nregion_max = [1.0, 1.0]\n\
          [[obstacle]]\nname = \"c\"\ncenter = [0.5, 0.5]\nsize = [0.1, 0.1]\n", 6, "`every`"),
    ];
    for (i, (text, line, needle)) in cases.iter().enumerate() {
        let path = dir.join(format!("case{i}.toml"));
        std::fs::write(&path, text).unwrap();
        let e = Arena::from_file(&path).unwrap_err();
        let msg = e.to_string();
        assert_eq!(e.line, Some(*line), "case {i}: {msg}");
        assert!(msg.starts_with(&format!("line {line}: ")) && msg.contains(needle), "case {i}: {msg}");
    }
    let missing = Arena::from_file(&dir.join("does-not-exist.toml")).unwrap_err();
    assert!(missing.line.is_none() && missing.to_string().contains("does-not-exist.toml"));
    std::fs::remove_dir_all(&dir).unwrap();
}
