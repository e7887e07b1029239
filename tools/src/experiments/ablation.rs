//! The ablation of `modrc reproduce`: the S&CM constructions Fig. 7 leaves open, each trained,
//! run over the selection seeds and scored, and the choice of the finalists and of the one that
//! ships.
//!
//! [`ablation_variants`] lists the variants (the short or the full [`Ablation`] list);
//! [`evaluate_variant`] runs one in the red-period arena (at the paper's start and from the spread
//! starts), scenarios 1 and 2, the risky configuration and seeded rooms and scores its
//! [`AblationRow`]; [`finalists`] and [`keep_first_best`] rank them, [`best_row`] names the one
//! that ships.

use modrc_sim::SimConfig;
use serde::Serialize;

use super::closed_loop::Stop;
use super::evaluate::{sweep, sweep_map, sweep_red_period_starts, sweep_rooms, Conditions, ReachSummary};
use super::metrics::RunMetrics;
use super::pipeline::{hierarchy_agent, OaRecipe, ScmVariant, TrainedScm};
use super::red_period::{red_period, PhaseMetrics};
use super::reproduce::{Scale, TrainingSummary, PERTURBATION};
use super::stats::{SuccessRate, Summary};
use crate::error::ToolError;
use crate::progress::Progress;
use crate::record::resolve_arena;
use crate::scm::{Construction, FirstLayer};

/// The ablation list of a reproduction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
pub enum Ablation {
    /// The paper's protocol, Fig. 7 with fill 0, the red-gated variants and the demonstrated
    /// switch, and over the exploring first layer the demonstrated switch with 0, 2 and 4 DAgger
    /// rounds and the red-gated construction (9 variants).
    Short,
    /// Also fill, speed source and y_prev noise one at a time, input noise, no direct inputs,
    /// half the data, half the neurons, the Q15 weight scheme and the demonstrated switch without
    /// y_prev noise, and the demonstrated switch with 2 DAgger rounds on the paper's first layer
    /// (21 variants; the paper-size reproduction then takes about 27 min on 2 cores).
    Full,
}

/// One ablation variant's closed-loop results.
#[derive(Clone, Debug, Serialize)]
pub struct AblationRow {
    /// The variant.
    pub variant: ScmVariant,
    /// Its training figures.
    pub training: TrainingSummary,
    /// Red-period arena: catches per run.
    pub catches: Summary,
    /// Red-period arena: runs with at least one catch.
    pub caught: SuccessRate,
    /// Red-period arena, the period started once from each of the spread starts
    /// ([`spread_starts`](super::red_period::spread_starts)) instead of the paper's: runs with at
    /// least one catch. Shown, not scored: at the paper's start alone a hierarchy that loops
    /// round the room catches by where its loop happens to be after 74 s, and this shows how much.
    pub caught_from_starts: SuccessRate,
    /// Red-period arena: steps from the object's appearance to the first catch.
    pub steps_to_first_catch: Summary,
    /// Collisions per run over the scored runs (red period, scenario 1, 2).
    pub collisions: Summary,
    /// Runs with a stall over all its runs.
    pub stalled_runs: usize,
    /// Red-period arena: spinning steps per run.
    pub spinning_steps: Summary,
    /// Red-period arena: runs that keep moving before and after the red period.
    pub keeps_moving: SuccessRate,
    /// Red-period arena: fraction of GS-like steps during / outside the red period.
    pub gs_fraction_during: Summary,
    /// Fraction of GS-like steps before the red period.
    pub gs_fraction_before: Summary,
    /// Scenario 1 reach.
    pub scenario1: ReachSummary,
    /// Scenario 2 reach.
    pub scenario2: ReachSummary,
    /// The risky configuration (Fig. 10b), run on after the catch: its stalled runs are scored,
    /// its catches are not (see `report.md`).
    pub risky: ReachSummary,
    /// Seeded random rooms, `room-<seed>` for each run seed, to the first catch: reaching the red
    /// object is scored, and so is not stalling.
    pub rooms: ReachSummary,
    /// Score used to pick the default (higher is better).
    pub score: f64,
}

/// The ablation's variants around the paper's protocol: the short list, or the full one (fill,
/// speed source, noises, direct inputs, size, data length, weight scheme).
pub fn ablation_variants(neurons: u32, list: Ablation) -> Vec<ScmVariant> {
    let paper = ScmVariant::paper(neurons);
    let v = |name: &str, f: &dyn Fn(&mut ScmVariant)| {
        let mut x = ScmVariant { name: name.into(), ..paper.clone() };
        f(&mut x);
        x
    };
    let best_guess = |x: &mut ScmVariant| {
        x.fill = 0.0;
        x.speeds_from_modules = true;
        x.feedback_noise = 0.1;
        x.construction = Construction::RedGated;
    };
    let demonstrated = |x: &mut ScmVariant| {
        x.construction = Construction::Demonstrated;
        x.speeds_from_modules = true;
        x.feedback_noise = 0.1;
    };
    // The same two constructions over the exploring first layer.
    let exploring = [
        v(EXPLORING_DEMONSTRATED, &|x| {
            demonstrated(x);
            x.oa_recipe = OaRecipe::Exploring;
        }),
        v("exploring OA, demonstrated switch + 2 DAgger rounds", &|x| {
            demonstrated(x);
            x.oa_recipe = OaRecipe::Exploring;
            x.dagger_rounds = 2;
        }),
        v("exploring OA, demonstrated switch + 4 DAgger rounds", &|x| {
            demonstrated(x);
            x.oa_recipe = OaRecipe::Exploring;
            x.dagger_rounds = 4;
        }),
        v("exploring OA, red-gated, fill 0, module speeds, y_prev noise 0.1", &|x| {
            best_guess(x);
            x.oa_recipe = OaRecipe::Exploring;
        }),
    ];
    if list == Ablation::Short {
        return vec![
            paper.clone(),
            v("fill 0, module speeds, y_prev noise 0.1 (Fig. 7)", &|x| {
                best_guess(x);
                x.construction = Construction::Fig7;
            }),
            v("red-gated, fill 0, module speeds, y_prev noise 0.1", &best_guess),
            v("red-gated, fill 1, teacher speeds", &|x| x.construction = Construction::RedGated),
            v(DEMONSTRATED, &demonstrated),
        ]
        .into_iter()
        .chain(exploring)
        .collect();
    }
    vec![
        paper.clone(),
        v("fill 0", &|x| x.fill = 0.0),
        v("fill 0, y_prev noise 0.1", &|x| {
            x.fill = 0.0;
            x.feedback_noise = 0.1;
        }),
        v("fill 1, module speeds", &|x| x.speeds_from_modules = true),
        v("fill 0, module speeds", &|x| {
            x.fill = 0.0;
            x.speeds_from_modules = true;
        }),
        v("fill 0, module speeds, y_prev noise 0.1 (Fig. 7)", &|x| {
            best_guess(x);
            x.construction = Construction::Fig7;
        }),
        v("red-gated, fill 1, teacher speeds", &|x| x.construction = Construction::RedGated),
        v("red-gated, fill 0, teacher speeds", &|x| {
            x.construction = Construction::RedGated;
            x.fill = 0.0;
        }),
        v("red-gated, fill 0, module speeds, y_prev noise 0.1", &best_guess),
        v("red-gated best + input noise 0.3", &|x| {
            best_guess(x);
            x.input_noise = 0.3;
        }),
        v("red-gated best, no direct inputs", &|x| {
            best_guess(x);
            x.direct_inputs = false;
        }),
        v("red-gated best, half the data", &|x| {
            best_guess(x);
            x.data_fraction = 0.5;
        }),
        v(&format!("red-gated best, {} neurons", (neurons / 2).max(20)), &|x| {
            best_guess(x);
            x.neurons = (neurons / 2).max(20);
        }),
        v("red-gated best, uniform Q15 weights", &|x| {
            best_guess(x);
            x.q15 = true;
        }),
        v(DEMONSTRATED, &demonstrated),
        v("demonstrated switch, no y_prev noise", &|x| {
            demonstrated(x);
            x.feedback_noise = 0.0;
        }),
        v("demonstrated switch + 2 DAgger rounds", &|x| {
            demonstrated(x);
            x.dagger_rounds = 2;
        }),
    ]
    .into_iter()
    .chain(exploring)
    .collect()
}

/// How many of the ablation's best constructions are rerun at the shipped S&CM size when the
/// ablation ran below it. At paper size the 300-neuron ranking did not carry over to 1200
/// neurons (seed 1: the best row caught in 17/20 red periods at 300 neurons, in 6/20 at 1200).
pub const FINALISTS: usize = 4;

/// The row that ships: the highest score, of equal scores the first listed (as `finalists`
/// ranks them and the final round keeps them).
pub fn best_row(rows: &[AblationRow]) -> Option<&AblationRow> {
    rows.iter().rev().max_by(|a, b| a.score.total_cmp(&b.score))
}

/// Keeps `item` in `best` if its score is higher than the kept one's: of equal scores the first
/// offered stays, as [`best_row`] ranks rows.
pub fn keep_first_best<T>(best: &mut Option<(f64, T)>, score: f64, item: T) {
    if best.as_ref().is_none_or(|(kept, _)| score > *kept) {
        *best = Some((score, item));
    }
}

/// The shipped forms (`at_shipped_size`) of the `count` best-scoring variants, best first, each
/// once; of equal scores the first listed ranks first.
pub fn finalists<'a>(
    scored: impl Iterator<Item = (f64, &'a ScmVariant)>,
    count: usize,
    at_shipped_size: impl Fn(&ScmVariant) -> ScmVariant,
) -> Vec<ScmVariant> {
    let mut ranked: Vec<(f64, &ScmVariant)> = scored.collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut chosen: Vec<ScmVariant> = Vec::new();
    for (_, v) in ranked {
        let shipped = at_shipped_size(v);
        if chosen.len() < count && !chosen.contains(&shipped) {
            chosen.push(shipped);
        }
    }
    chosen
}

/// The ablation's demonstrated-switch variant (`RedSwitch` in `scm-train`, module speeds).
pub const DEMONSTRATED: &str = "demonstrated switch, module speeds, y_prev noise 0.1";

/// The demonstrated switch over the exploring first layer (`RedSwitch` over the wall follower).
pub const EXPLORING_DEMONSTRATED: &str = "exploring OA, demonstrated switch, module speeds, y_prev noise 0.1";

/// `v`, or `fallback` where it is not finite (a mean over no run).
fn finite_or(v: f64, fallback: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        fallback
    }
}

/// A row's score (higher is better): the fractions of runs that catch, reach and keep moving,
/// less collisions and stalls, plus the rooms reached, with a small tie-breaker for speed. The
/// red period scores at the paper's start; its catches from the spread starts are shown, not
/// scored (`docs/oa-teacher.md` measures scoring them).
fn score(row: &AblationRow) -> f64 {
    let runs = (row.caught.trials + row.scenario1.success.trials + row.scenario2.success.trials).max(1) as f64;
    let collision_rate = row.collisions.mean.max(0.0);
    row.caught.fraction() + row.scenario1.success.fraction() + row.scenario2.success.fraction() + row.keeps_moving.fraction()
        - 0.5 * collision_rate
        - row.stalled_runs as f64 / runs
        // The hierarchy must not stall in the risky configuration (its catches there are not scored).
        - row.risky.stalled_runs as f64 / row.risky.success.trials.max(1) as f64
        // Rooms no built-in arena resembles: reach the red object, do not stall.
        + row.rooms.success.fraction()
        - row.rooms.stalled_runs as f64 / row.rooms.success.trials.max(1) as f64
        // Faster is better, a small tie-breaker (at most 0.1).
        - 0.1 * ((finite_or(row.scenario1.time_s.mean, 1000.0) + finite_or(row.scenario2.time_s.mean, 1000.0)) / 2000.0)
            .clamp(0.0, 1.0)
}

/// Evaluates one trained variant on `seed_list`: its ablation row, and its runs in the rooms
/// `room-<seed>` of `seed_list` (the row keeps only their summary).
pub fn evaluate_variant(
    sim: &SimConfig,
    variant: &ScmVariant,
    scm: &TrainedScm,
    layer: FirstLayer<'_>,
    scale: &Scale,
    seed_list: &[u64],
    progress: &Progress,
) -> Result<(AblationRow, Vec<RunMetrics>), ToolError> {
    let agent = hierarchy_agent(layer.oa, layer.gs, &scm.esn, 0)?;
    let conditions = Conditions { sim: *sim, perturbation: PERTURBATION };
    let red = resolve_arena("hierarchy")?;
    let period = red_period(&red).unwrap_or((0, u64::MAX));
    let bar = progress.bar(seed_list.len() as u64, &format!("ablation {}: red period", variant.name));
    let phases = sweep_map(&conditions, &red, &agent, seed_list, Stop::steps(scale.red_period_steps), &bar, |e| {
        (PhaseMetrics::of(e, period), RunMetrics::of(e, "hierarchy"))
    })?;
    let bar = progress.bar(seed_list.len() as u64, &format!("ablation {}: red period at other starts", variant.name));
    let from_starts =
        sweep_red_period_starts(&conditions, &red, &agent, seed_list, scale.red_period_steps, &bar, PhaseMetrics::of)?;
    let reach = |name: &str, stop: Stop| -> Result<(Vec<RunMetrics>, ReachSummary), ToolError> {
        let label = format!("ablation {}: {name}", variant.name);
        let runs = sweep(&conditions, &resolve_arena(name)?, &agent, seed_list, stop, progress, &label)?;
        let summary = ReachSummary::of(&runs, stop);
        Ok((runs, summary))
    };
    let (s1_runs, s1) = reach("scenario1", scale.ablation_reach_stop())?;
    let (s2_runs, s2) = reach("scenario2", scale.ablation_reach_stop())?;
    let (_, risky) = reach("risky", Stop::steps(scale.risky_steps))?;
    // The rooms run as long as the reported ones (step 9), so that the two sets compare.
    let room_label = format!("ablation {}: rooms", variant.name);
    let room_runs =
        sweep_rooms(sim, seed_list, &agent, PERTURBATION.sensor_noise, scale.reach_stop(), progress, &room_label)?;
    let rooms = ReachSummary::of(&room_runs, scale.reach_stop());
    let all: Vec<&RunMetrics> = phases.iter().map(|(_, r)| r).chain(&s1_runs).chain(&s2_runs).collect();
    let mut row = AblationRow {
        variant: variant.clone(),
        training: TrainingSummary::of_scm(scm, variant.neurons as usize),
        catches: Summary::of(phases.iter().map(|(p, _)| p.catches as f64)),
        caught: SuccessRate::of(phases.iter().map(|(p, _)| p.catches > 0)),
        caught_from_starts: SuccessRate::of(from_starts.iter().map(|p| p.catches > 0)),
        steps_to_first_catch: Summary::of(phases.iter().filter_map(|(p, _)| p.steps_to_first_catch.map(|s| s as f64))),
        collisions: Summary::of(all.iter().map(|r| r.collisions as f64)),
        stalled_runs: all.iter().filter(|r| r.stalled).count(),
        spinning_steps: Summary::of(phases.iter().map(|(_, r)| r.spinning_steps as f64)),
        keeps_moving: SuccessRate::of(phases.iter().map(|(p, _)| p.keeps_moving())),
        gs_fraction_during: Summary::of(phases.iter().map(|(p, _)| p.during.gs_fraction)),
        gs_fraction_before: Summary::of(phases.iter().map(|(p, _)| p.before.gs_fraction)),
        scenario1: s1,
        scenario2: s2,
        risky,
        rooms,
        score: 0.0,
    };
    row.score = score(&row);
    Ok((row, room_runs))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row that catches in every red period, reaches both scenarios in 30 s and 60 s and every
    /// room, never collides, stalls or stops moving.
    fn flawless() -> AblationRow {
        let all = SuccessRate { successes: 20, trials: 20 };
        AblationRow {
            variant: ScmVariant::paper(100),
            training: TrainingSummary {
                module: "scm".into(),
                neurons: 100,
                nrmse_train: 0.1,
                nrmse_validation: 0.1,
                nrmse_free_run: 0.1,
                ridge: 1e-6,
                speed_inputs_nrmse: None,
                degenerate: None,
            },
            catches: Summary::of([1.0; 20]),
            caught: all,
            caught_from_starts: all,
            steps_to_first_catch: Summary::of([100.0; 20]),
            collisions: Summary::of([0.0; 60]),
            stalled_runs: 0,
            spinning_steps: Summary::of([0.0; 20]),
            keeps_moving: all,
            gs_fraction_during: Summary::of([0.5; 20]),
            gs_fraction_before: Summary::of([0.0; 20]),
            scenario1: ReachSummary::uniform(20, 30.0, 0),
            scenario2: ReachSummary::uniform(20, 60.0, 0),
            risky: ReachSummary::uniform(20, 50.0, 0),
            rooms: ReachSummary::uniform(20, 40.0, 0),
            score: 0.0,
        }
    }

    #[test]
    fn the_score_adds_each_success_rate_and_takes_off_collisions_stalls_and_time() {
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let best = score(&flawless());
        assert!(close(best, 5.0 - 0.1 * 90.0 / 2000.0), "{best}");
        let with = |f: &dyn Fn(&mut AblationRow)| {
            let mut row = flawless();
            f(&mut row);
            best - score(&row)
        };
        assert!(close(with(&|r| r.caught.successes = 15), 0.25), "a quarter of the red periods missed");
        assert!(close(with(&|r| r.caught_from_starts.successes = 0), 0.0), "shown, not scored");
        assert!(close(with(&|r| r.collisions = Summary::of([0.4; 60])), 0.2), "half the collisions per run");
        assert!(close(with(&|r| r.stalled_runs = 6), 0.1), "a stall over the 60 scored runs");
        assert!(close(with(&|r| r.risky.stalled_runs = 5), 0.25), "risky stalls count, risky catches do not");
        assert!(close(with(&|r| r.risky.success.successes = 0), 0.0));
        assert!(
            close(with(&|r| r.rooms = ReachSummary::uniform(10, 40.0, 4)), 0.5 + 0.2),
            "rooms missed and stalled in"
        );
        let missed = with(&|r| r.scenario2 = ReachSummary::uniform(0, f64::NAN, 0));
        assert!(close(missed, 1.0 + 0.1 * (1030.0 - 90.0) / 2000.0), "no run reached: {missed}");
        assert!(with(&|r| r.scenario1 = ReachSummary::uniform(20, 40.0, 0)) > 0.0, "slower is worse");
    }

    #[test]
    fn the_full_ablation_covers_every_choice_the_issue_names_and_contains_the_short_list() {
        let short = ablation_variants(300, Ablation::Short);
        let full = ablation_variants(300, Ablation::Full);
        assert!(short.iter().all(|v| full.contains(v)), "the short list is part of the full one");
        let paper = ScmVariant::paper(300);
        assert_eq!(full[0], paper);
        let differs = |f: &dyn Fn(&ScmVariant) -> bool| full.iter().any(f);
        assert!(differs(&|v| v.fill != paper.fill));
        assert!(differs(&|v| v.speeds_from_modules != paper.speeds_from_modules));
        assert!(differs(&|v| v.feedback_noise != paper.feedback_noise));
        assert!(differs(&|v| v.input_noise != paper.input_noise));
        assert!(differs(&|v| v.direct_inputs != paper.direct_inputs));
        assert!(differs(&|v| v.neurons != paper.neurons));
        assert!(differs(&|v| v.data_fraction != paper.data_fraction));
        assert!(differs(&|v| v.q15 != paper.q15));
        assert!(differs(&|v| v.oa_recipe != paper.oa_recipe));
        assert!(differs(&|v| v.dagger_rounds != paper.dagger_rounds));
        let mut names: Vec<_> = full.iter().map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), full.len(), "variant names are unique");
    }

    #[test]
    fn the_final_round_takes_the_best_distinct_constructions_first_of_equals_first() {
        let full = ablation_variants(300, Ablation::Full);
        // A size or data-length variant ships as the construction it varies.
        let shipped = |v: &ScmVariant| ScmVariant {
            name: String::new(),
            neurons: 1200,
            data_fraction: 1.0,
            q15: false,
            ..v.clone()
        };
        let score = |name: &str| match name {
            "red-gated best, half the data" => 3.0,
            "red-gated, fill 0, module speeds, y_prev noise 0.1" => 3.0,
            DEMONSTRATED => 2.0,
            EXPLORING_DEMONSTRATED => 2.0,
            _ => 1.0,
        };
        let pick = |count| finalists(full.iter().map(|v| (score(&v.name), v)), count, shipped);
        let by_name = |name: &str| shipped(full.iter().find(|v| v.name == name).unwrap());
        let chosen = pick(3);
        assert_eq!(chosen.len(), 3);
        // Half the data and the red-gated best share one shipped construction: it runs once.
        assert_eq!(chosen[0], by_name("red-gated, fill 0, module speeds, y_prev noise 0.1"));
        assert_eq!(chosen[1], by_name(DEMONSTRATED), "of equal scores the first listed");
        assert_eq!(chosen[2], by_name(EXPLORING_DEMONSTRATED));
        assert_eq!(pick(1), chosen[..1]);
        assert!(pick(0).is_empty());
        assert!(chosen.iter().all(|v| v.neurons == 1200 && v.data_fraction == 1.0 && !v.q15));
    }

    #[test]
    fn the_kept_best_is_the_first_of_the_highest_scores() {
        let mut best = None;
        for (score, name) in [(1.0, "a"), (3.0, "b"), (2.0, "c"), (3.0, "d")] {
            keep_first_best(&mut best, score, name);
        }
        assert_eq!(best, Some((3.0, "b")));
    }
}
