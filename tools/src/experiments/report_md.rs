//! `report.md` of a reproduction: every result beside the paper's own figure or number, and a
//! plain statement wherever ours differs.

use std::collections::BTreeMap;
use std::path::Path;

use modrc_core::normalise::InputMap;

use super::ablation::{best_row, AblationRow};
use super::closed_loop::CONTROL_STEP_S;
use super::evaluate::ReachSummary;
use super::metrics::RunMetrics;
use super::pipeline::{OaInputs, OaRecipe};
use super::red_period::{PhaseMetrics, RedPeriodStarts, EARLIEST_START_STEP, START_SPACING_STEPS};
use super::reproduce::{
    paper, time_pm, Fig5aWithSensors, RecipeSeedFig5a, Results, Scenario1Placement, Table1, FIRMWARE_DIR,
    FOLLOW_GATE_SMALL_WEIGHTS_PLOT,
};
use super::stats::PairedTimes;
use crate::record::{SearchTurn, SensorModel};
use crate::report::{minutes_seconds, p_value, Markdown};

fn reach_cells(r: &ReachSummary) -> Vec<String> {
    vec![
        time_pm(&r.time_s),
        r.distance_m.display(2),
        r.success.display(),
        r.stalled_runs.to_string(),
        r.collisions.display(2),
    ]
}

fn phase_line(name: &str, p: &PhaseMetrics) -> String {
    format!(
        "{name}: {} catches in the red period (first after {}), {} collisions; before the red period {:.2} m travelled, \
         {} stalled / {} spinning steps, GS-like {:.0}%; during it GS-like {:.0}%; after it {:.2} m, {} stalled / {} spinning steps.",
        p.catches,
        p.steps_to_first_catch.map_or("—".into(), |s| format!("{s} steps")),
        p.collisions,
        p.before.distance_m,
        p.before.stalled_steps,
        p.before.spinning_steps,
        100.0 * p.before.gs_fraction,
        100.0 * p.during.gs_fraction,
        p.after.distance_m,
        p.after.stalled_steps,
        p.after.spinning_steps
    )
}

fn image(md: &mut Markdown, r: &Results, stem: &str, alt: &str) {
    let png = format!("{stem}.png");
    if r.plots.iter().any(|p| p == &png) {
        md.image(alt, &png);
    }
}

/// Writes the report of `r` to `path` atomically.
pub fn write_report(r: &Results, path: &Path) -> Result<(), crate::error::ToolError> {
    let mut md = Markdown::new();
    let size = if r.quick { "quick size (small reservoirs, short demonstrations)" } else { "the paper's sizes" };
    md.heading(1, "modrc reproduce — Modular RC networks for imitation learning of multiple robot behaviours");
    md.paragraph(&format!(
        "Reproduced at {size} from pipeline seed {} (`--seed`: the demonstrations and the reservoirs) in {:.0} s \
         of wall-clock time. Repeated experiments use {} seeds; seed `s` moves the \
         start by up to ±{:.0} cm in x and y and ±{:.2} rad in heading, adds Gaussian noise σ = {} to the distance \
         values (0..255) and seeds the simulator. Time and distance are measured to the first catch (the robot centre \
         within the arena's catch distance of the red object). Stall: a 10 s window with < 1 cm of travel and \
         < 0.1 rad of turning; spin: < 1 cm of travel but more turning (the simulator's definitions). \
         **Held-out runs**: the ablation, the final round and the firmware's round choose on seeds {}; \
         every result of a shipped hierarchy (Fig. 8/9 over seeds, Table I, Fig. 10b, the firmware's row) runs on \
         seeds {}, whose start poses and sensor noise no choice saw.",
        r.pipeline_seed,
        r.wall_clock_s,
        r.seeds,
        100.0 * r.perturbation.position_m,
        r.perturbation.heading_rad,
        r.perturbation.sensor_noise,
        selection_seeds(r),
        reported_seeds(r),
    ));
    md.paragraph(sensors_paragraph(r.sensors));
    if r.search == SearchTurn::WallGated {
        let (gated, constant) = (SearchTurn::WallGated.switch(), SearchTurn::Constant.switch());
        md.paragraph(&format!(
            "**Search turn**: the switch teacher mixes {:.2} of goal seeking's search turn into avoidance along a \
             wall on the left and {:.2} in the open (`--search wall-gated`; the default is {:.2} everywhere), in its \
             demonstrations, its DAgger labels and its own runs.",
            gated.search_share,
            gated.search_share * gated.search_open,
            constant.search_share
        ));
    }
    if r.quick {
        md.paragraph(
            "**Quick mode**: the numbers below come from small networks and are a smoke test of the pipeline, \
             not the paper-size result; run `modrc reproduce` without `--quick` for that.",
        );
    }

    md.heading(2, "Training");
    let rows: Vec<Vec<String>> = r
        .training
        .iter()
        .map(|t| {
            vec![
                t.module.clone(),
                t.neurons.to_string(),
                format!("{:.4}", t.nrmse_train),
                format!("{:.4}", t.nrmse_validation),
                format!("{:.4}", t.nrmse_free_run),
                format!("{:.1e}", t.ridge),
                t.speed_inputs_nrmse.map_or("".into(), |v| format!("{v:.4}")),
                t.degenerate.map_or("".into(), |d| if d { "yes".into() } else { "no".into() }),
            ]
        })
        .collect();
    md.table(
        &["module", "neurons", "NRMSE train", "validation", "free-run", "ridge", "speed inputs alone", "degenerate"],
        &rows,
    );
    md.paragraph(
        "\"Speed inputs alone\" is the validation NRMSE of a linear fit of the S&CM's target on its four speed \
         inputs only; near zero means the readout can copy its inputs (the degenerate `y ≈ y_OA + y_GS − fill`), \
         so a low S&CM NRMSE says nothing about closed-loop behaviour.",
    );

    md.heading(2, "Fig. 5a — learned OA in an unseen room (paper: same behaviour as the teacher, from any start)");
    md.table(&FIG5A_COLUMNS, &fig5a_rows(&r.fig5a));
    let total: usize = r.fig5a.iter().map(|m| m.collisions).sum();
    md.paragraph(&if total == 0 {
        "As in the paper: 4000 samples in a room never seen in training without a collision, from every start.".into()
    } else {
        let clean_with_other_inputs = r.fig5a_inputs.last().is_some_and(|x| x.collisions() == 0);
        format!(
            "**Differs from the paper**: {total} collisions in total over the starts (by obstacle: {}).{}{}{}",
            by_obstacle(&r.fig5a_touched),
            on_thin_boards("this module", &r.fig5a_touched, &r.fig5a_thin_boards, r.sensors),
            if clean_with_other_inputs {
                " The exploring recipe with the follow-gate map and small input weights drives these starts without \
                 a collision (below)."
            } else {
                ""
            },
            if r.fig5a_lobe.is_some() {
                " The same recipes with lobe sensors, which see a tip, follow below."
            } else {
                ""
            }
        )
    });
    image(&mut md, r, "fig5a_oa", "Fig. 5a");

    let shipped_layer = match r.default_variant.oa_recipe {
        OaRecipe::Paper => "the paper's OA module above",
        OaRecipe::Exploring => "this exploring OA module",
    };
    md.heading(3, "The same with the exploring OA recipe");
    md.paragraph(&format!(
        "`WallFollower` as the teacher (memoryless, reacts late, follows walls on its left), recorded with action \
         noise σ = 60 steps/s (the labels stay the teacher's), trained with a bias of 1.0 on half the neurons and \
         noise 0.6 on `y_prev`, then two rounds of DAgger in the training arena (the module drives, half \
         the steps the teacher does, the teacher labels; `docs/oa-teacher.md`). The ablation below tries both \
         first layers; the default hierarchy uses {shipped_layer}."
    ));
    md.table(&FIG5A_COLUMNS, &fig5a_rows(&r.fig5a_exploring));
    let stalled = |runs: &[RunMetrics]| runs.iter().map(|m| m.stalled_steps).sum::<usize>();
    let distance = |runs: &[RunMetrics]| runs.iter().map(|m| m.distance_m).sum::<f64>();
    md.paragraph(&format!(
        "Over the 4 starts: {} collisions ({}), {} stalled steps and {:.1} m travelled, against {} collisions, {} \
         stalled steps and {:.1} m for the paper's recipe above.{}",
        r.fig5a_exploring.iter().map(|m| m.collisions).sum::<usize>(),
        by_obstacle(&r.fig5a_exploring_touched),
        stalled(&r.fig5a_exploring),
        distance(&r.fig5a_exploring),
        total,
        stalled(&r.fig5a),
        distance(&r.fig5a),
        on_thin_boards("the exploring module", &r.fig5a_exploring_touched, &r.fig5a_thin_boards, r.sensors),
    ));
    if !r.fig5a_exploring_over_seeds.is_empty() {
        md.paragraph(&over_seeds(&r.fig5a_exploring_over_seeds, "fig5a_exploring_over_seeds"));
    }
    image(&mut md, r, "fig5a_oa_exploring", "Fig. 5a, exploring recipe");
    fig5a_inputs(&mut md, r);
    if let Some(lobe) = &r.fig5a_lobe {
        fig5a_with_lobes(&mut md, r, lobe);
    }

    md.heading(2, "Fig. 5b — learned GS, target at 1 → 2 → 3 → 4 (paper: consistent goal seeking over 4000 samples)");
    md.paragraph(&format!(
        "{} catches in {} steps (steps between catches: {:?}); {} collisions, {:.2} m travelled. {}",
        r.fig5b.catches,
        r.fig5b.steps,
        r.fig5b.steps_between_catches,
        r.fig5b.collisions,
        r.fig5b.distance_m,
        if r.fig5b.catches >= 4 {
            "As in the paper: all four successive targets are reached."
        } else {
            "**Differs from the paper**: fewer than the four successive targets were reached."
        }
    ));
    image(&mut md, r, "fig5b_gs", "Fig. 5b");

    md.heading(2, "The paper's Fig. 7 protocol, as written");
    md.paragraph(&format!(
        "Fill value 1 for the absent module's speed inputs, the teachers' speeds as the present module's speed \
         inputs, teacher forcing, no noise. {}",
        phase_line("Red-period arena, seed 0", &r.paper_protocol)
    ));
    let t = &r.table1;
    md.paragraph(&format!(
        "Over {} seeds it reaches the target in scenario 1 in {} of the runs and in scenario 2 in {} (Table I below).",
        r.seeds,
        t.paper_protocol_s1.success.display(),
        t.paper_protocol_s2.success.display()
    ));
    image(&mut md, r, "fig8_paper_protocol", "Fig. 8 with the paper's protocol");

    md.heading(2, "Ablation of the S&CM's training choices");
    md.paragraph(&format!(
        "Each variant is trained on the same demonstrations (S&CM at {} neurons unless named) over the paper's OA \
         module, or over the exploring one where the name says so (with that recipe's demonstrations), then \
         run for {} selection seeds in the red-period arena ({} steps) and in scenarios 1 and 2 (until the first catch, at \
         most {}). Collisions and stalls are counted over all three. The score adds the success fractions (caught \
         in the red period, reached in scenario 1, reached in scenario 2, kept moving outside the red period) and \
         subtracts half the mean collisions per run and the fraction of runs with a stall, with the mean time to \
         the target as a small tie-breaker. In the risky configuration ({} steps, on after the catch) the \
         hierarchy must not stall, so the fraction of its runs that stall there is subtracted too; its catches \
         there are shown but not scored (a score with them picked a construction that did worse in the red \
         period at the shipped size, `docs/oa-teacher.md`). So are the catches when the red period is run once \
         more per seed, seed k's starting after {EARLIEST_START_STEP} + {START_SPACING_STEPS}·k samples, from \
         every point of a loop round the room (as below Fig. 8): they show how much a construction's catches at \
         the paper's start owe to where its loop happens to be when that period starts (scoring them half and half \
         with those is measured in `docs/oa-teacher.md`). Last, one seeded random room per selection seed \
         (`room-{}` … `room-{}`, unlike any of the paper's arenas, and other rooms than the unseen ones \
         below), run like those: the fraction of rooms where it reaches the red object is added and the \
         fraction where it stalls subtracted.",
        r.scale.ablation_neurons,
        r.seeds,
        r.scale.red_period_steps,
        minutes_seconds(r.scale.ablation_reach_stop().limit_s()),
        r.scale.risky_steps,
        r.selection_seeds_from,
        r.selection_seeds_from + r.seeds as u64 - 1
    ));
    ablation_table(&mut md, &r.ablation);
    if !r.final_round.is_empty() {
        md.heading(3, "Final round at the shipped size");
        md.paragraph(&format!(
            "The ablation's {} best constructions by score, retrained at {} S&CM neurons with all of the data and \
             N(0, 1) weights, run and scored the same way; the best of them ships. (At the ablation's size the \
             ranking does not carry over reliably; `docs/oa-teacher.md`.)",
            r.final_round.len(),
            r.default_variant.neurons
        ));
        ablation_table(&mut md, &r.final_round);
    }
    let scored = if r.final_round.is_empty() { &r.ablation } else { &r.final_round };
    let best = best_row(scored);
    if let Some(b) = best {
        md.paragraph(&format!(
            "**Default hierarchy**: `{}` ({}), the highest-scoring construction (of the final round, where there is one){}; \
             trained with {} S&CM neurons, all of the data and N(0, 1) weights for the results below (the ablation chooses how the \
             S&CM is trained, not its size or weights). On the selection runs that row caught a target in the red period in {} of \
             the runs ({} from the other starts), reached the target in scenario 1 in {} and in scenario 2 in {}, caught it in the risky \
             configuration in {} ({} runs stalled there), and kept moving outside the red period in {}.",
            r.default_variant.name,
            r.default_variant.describe(),
            if b.variant.name == r.default_variant.name {
                String::new()
            } else {
                format!(" (row `{}`)", b.variant.name)
            },
            r.default_variant.neurons,
            b.caught.display(),
            b.caught_from_starts.display(),
            b.scenario1.success.display(),
            b.scenario2.success.display(),
            b.risky.success.display(),
            b.risky.stalled_runs,
            b.keeps_moving.display()
        ));
    }

    md.heading(2, "Fig. 8 / Fig. 9 — the default hierarchy with a red period");
    md.paragraph(&format!(
        "Paper: without red the robot combines OA with GS's turning (a wall follower near a border); when the red \
         object appears (after 1164 samples) it drives to it, finds it again after each move, and returns to the \
         previous behaviour when the object is removed (716 samples later). Ours: {}",
        phase_line("seed 0", &r.fig8)
    ));
    let n = r.red_period_over_seeds.len();
    let caught = r.red_period_over_seeds.iter().filter(|p| p.catches > 0).count();
    let moving = r.red_period_over_seeds.iter().filter(|p| p.keeps_moving()).count();
    let collisions: usize = r.red_period_over_seeds.iter().map(|p| p.collisions).sum();
    let teacher = &r.switch_teacher_red_period;
    md.paragraph(&format!(
        "Over {n} seeds: a catch in the red period in {caught}/{n} runs, kept moving before and after it in \
         {moving}/{n}, {collisions} collisions in total. The switch teacher (`RedSwitch` over the first layer's \
         OA teacher, what the demonstrated construction imitates) in the same runs: a catch in {}/{}, {} \
         collisions.{}",
        teacher.iter().filter(|p| p.catches > 0).count(),
        teacher.len(),
        teacher.iter().map(|p| p.collisions).sum::<usize>(),
        with_single_rays(
            r.sensors,
            " (A convex corner or a board's tip beside the path falls between two of the eight single rays, so \
             hand-written controllers brush too; `docs/oa-teacher.md`.)"
        )
    ));
    md.paragraph(&red_period_starts_paragraph(r));
    image(&mut md, r, "fig8_hierarchy", "Fig. 8");
    image(&mut md, r, "fig9_states", "Fig. 9");

    md.heading(2, "Table I — time and distance to the target");
    md.paragraph(&format!(
        "Mean ± sd over the successful runs of {} seeds (the paper: 5 runs, means only); runs stop at the first \
         catch or after {}.",
        r.seeds,
        minutes_seconds(r.scale.reach_stop().limit_s())
    ));
    let paper_cells =
        |p: (f64, f64)| vec![minutes_seconds(p.0), format!("{:.2}", p.1), "5/5 (paper)".into(), "".into()];
    let mut rows = Vec::new();
    for (name, ours, p) in [
        ("RC method (default hierarchy), scenario 1", &t.rc_s1, Some(paper::RC_S1)),
        ("RC method (default hierarchy), scenario 2", &t.rc_s2, Some(paper::RC_S2)),
        ("vector method (teachers), scenario 1", &t.vector_s1, Some(paper::VECTOR_S1)),
        ("vector method (teachers), scenario 2", &t.vector_s2, Some(paper::VECTOR_S2)),
        ("vector method (the hierarchy's first layer), scenario 1", &t.vector_modules_s1, None),
        ("vector method (the hierarchy's first layer), scenario 2", &t.vector_modules_s2, None),
        ("RC, paper's Fig. 7 protocol, scenario 1", &t.paper_protocol_s1, None),
        ("RC, paper's Fig. 7 protocol, scenario 2", &t.paper_protocol_s2, None),
        ("switch teacher (the demonstrator), scenario 1", &t.switch_teacher_s1, None),
        ("switch teacher (the demonstrator), scenario 2", &t.switch_teacher_s2, None),
    ] {
        let mut row = vec![name.to_string()];
        row.extend(reach_cells(ours));
        row.extend(p.map_or_else(|| vec![String::new(); 2], |p| paper_cells(p)[..2].to_vec()));
        rows.push(row);
    }
    md.table(
        &[
            "method, scenario",
            "time (ours)",
            "distance m (ours)",
            "reached",
            "stalled runs",
            "collisions/run",
            "time (paper)",
            "distance m (paper)",
        ],
        &rows,
    );
    let mut notes = Vec::new();
    let rc_ok = t.rc_s1.success.fraction() >= 0.95 && t.rc_s2.success.fraction() >= 0.95;
    notes.push(if rc_ok {
        "As in the paper, the RC method reaches the target in both scenarios (≥ 95% of the seeds).".to_string()
    } else {
        format!(
            "**Differs from the paper**: the RC method reaches the target in {} (scenario 1) and {} (scenario 2) of the seeds.",
            t.rc_s1.success.display(),
            t.rc_s2.success.display()
        )
    });
    notes.push(scenario_1_verdict(t));
    let v2_worse = t.vector_s2.success.fraction() < t.rc_s2.success.fraction()
        || t.vector_s2.time_s.mean > 1.5 * t.rc_s2.time_s.mean;
    notes.push(if v2_worse {
        format!(
            "As in the paper, the vector method does much worse in scenario 2 (obstacle A hides the target): reached in {}. {}",
            t.vector_s2.success.display(),
            seed_by_seed(&t.vector_vs_rc_s2)
        )
    } else {
        "**Differs from the paper**: the vector method is not much slower than the RC method in scenario 2.".into()
    });
    md.bullets(&notes);
    scenario1_placements(&mut md, r);
    image(&mut md, r, "fig10a_scenario1", "Fig. 10a scenario 1");
    image(&mut md, r, "fig10a_scenario2", "Fig. 10a scenario 2");

    md.heading(2, "Fig. 10b — the risky configuration");
    let rc_stalls = r.risky.rc.iter().filter(|m| m.stalled).count();
    let v_stalls = r.risky.vector.iter().filter(|m| m.stalled).count();
    let rc_catch = r.risky.rc.iter().filter(|m| m.catches > 0).count();
    let v_catch = r.risky.vector.iter().filter(|m| m.catches > 0).count();
    let rc_coll: usize = r.risky.rc.iter().map(|m| m.collisions).sum();
    let short = |runs: &[RunMetrics]| runs.iter().filter(|m| m.stalled_before_first_catch).count();
    let (rc_short, v_short) = (short(&r.risky.rc), short(&r.risky.vector));
    md.paragraph(&format!(
        "Paper: the vector method's two commands cancel and the robot stops; the hierarchy avoids the obstacles. \
         Ours over {} seeds ({} steps each): the vector method stalled in {v_stalls} runs ({v_short} short of the \
         target) and caught the target in {v_catch}; the default hierarchy stalled in {rc_stalls} runs \
         ({rc_short} short of the target, {} only after the catch, when the object is gone and OA alone must \
         leave the pocket), caught the target in {rc_catch}, with {rc_coll} collisions in total. {}",
        r.risky.rc.len(),
        r.scale.risky_steps,
        rc_stalls - rc_short,
        if v_stalls > 0 && rc_stalls == 0 {
            "As in the paper."
        } else {
            "**Differs from the paper** (see the counts)."
        }
    ));
    let vm = &r.risky.vector_modules;
    md.paragraph(&format!(
        "The vector method over the default hierarchy's own first layer ({} OA module): stalled in {} runs ({} \
         short of the target), caught the target in {}.",
        r.default_variant.oa_recipe.name(),
        vm.iter().filter(|m| m.stalled).count(),
        short(vm),
        vm.iter().filter(|m| m.catches > 0).count()
    ));
    image(&mut md, r, "fig10b_risky", "Fig. 10b");

    md.heading(2, "The firmware's hierarchy (uniform Q15 weights)");
    md.paragraph(&format!(
        "The firmware (`firmware-template`) does not store the recurrent weights: it regenerates uniform Q15 \
         weights on the robot from each reservoir's seed (`SeededQ15`), bit for bit as the host computes them. \
         Those are other random weights than the N(0, 1) ones above, and a construction that works on one draw \
         can fail on another. So the {} best constructions (of the final round, else of the ablation) are \
         retrained at the shipped sizes with that scheme, all three modules, and run and scored like the \
         ablation on the selection seeds; the best is the firmware's hierarchy: `{}`, run again on the reported \
         seeds. Its blobs are {}; \
         `cargo run --release -p modrc-core --example firmware_vectors -- --blobs OUT/{FIRMWARE_DIR}` (from the \
         workspace root; `OUT` is this directory) checks that they load as the firmware's types and puts them \
         in `firmware-template/vectors/`. The firmware's types have the paper's sizes, so only a paper-size \
         run's blobs fit it.",
        r.firmware_round.len(),
        r.firmware.variant.name,
        r.firmware_blobs.iter().map(|b| format!("`{b}`")).collect::<Vec<_>>().join(", ")
    ));
    md.paragraph(&format!("The firmware's round, on the selection seeds {}:", selection_seeds(r)));
    ablation_table(&mut md, &r.firmware_round);
    md.paragraph(&format!("The firmware's hierarchy on the reported seeds {}:", reported_seeds(r)));
    ablation_table(&mut md, std::slice::from_ref(&r.firmware));

    unseen_rooms(&mut md, r);

    md.heading(2, "Files");
    md.bullets(&[
        "`results.json` — every number above, machine-readable".to_string(),
        format!(
            "{} — the default hierarchy's weights (`modrc run --controller hierarchy --oa-blob oa.blob --gs-blob \
             gs.blob --scm-blob scm.blob`; N(0, 1) weights)",
            r.blobs.iter().map(|b| format!("`{b}`")).collect::<Vec<_>>().join(", ")
        ),
        format!(
            "{} — the firmware's hierarchy (uniform Q15 weights; `modrc run` takes them too)",
            r.firmware_blobs.iter().map(|b| format!("`{b}`")).collect::<Vec<_>>().join(", ")
        ),
    ]);
    md.bullets(&r.plots.iter().map(|p| format!("`{p}`")).collect::<Vec<_>>());
    md.write(path)
}

/// The selection runs' seeds, `from–to`.
fn selection_seeds(r: &Results) -> String {
    format!("{}–{}", r.selection_seeds_from, r.selection_seeds_from + r.seeds as u64 - 1)
}

/// The reported runs' seeds, `0–to`.
fn reported_seeds(r: &Results) -> String {
    format!("0–{}", r.seeds - 1)
}

/// One row per ablation variant.
fn ablation_table(md: &mut Markdown, rows_in: &[AblationRow]) {
    let rows: Vec<Vec<String>> = rows_in
        .iter()
        .map(|a| {
            vec![
                a.variant.name.clone(),
                a.training.nrmse_free_run.to_string().chars().take(6).collect(),
                if a.training.degenerate == Some(true) { "yes".into() } else { "no".into() },
                a.catches.display(1),
                a.caught.display(),
                a.caught_from_starts.display(),
                a.steps_to_first_catch.display(0),
                a.keeps_moving.display(),
                a.spinning_steps.display(0),
                a.collisions.display(2),
                a.stalled_runs.to_string(),
                a.scenario1.success.display(),
                time_pm(&a.scenario1.time_s),
                a.scenario2.success.display(),
                time_pm(&a.scenario2.time_s),
                a.risky.success.display(),
                a.risky.stalled_runs.to_string(),
                a.rooms.success.display(),
                a.rooms.stalled_runs.to_string(),
                format!("{:.2}", a.score),
            ]
        })
        .collect();
    md.table(
        &[
            "variant",
            "free-run NRMSE",
            "degenerate",
            "catches (red period)",
            "runs with a catch",
            "a catch from other starts",
            "steps to 1st catch",
            "keeps moving",
            "spinning steps",
            "collisions/run",
            "stalled runs",
            "scenario 1 reached",
            "s1 time",
            "scenario 2 reached",
            "s2 time",
            "risky: caught",
            "risky: stalled",
            "rooms: reached",
            "rooms: stalled",
            "score",
        ],
        &rows,
    );
}

/// The seeded random rooms: what the shipped behaviours do in arenas no choice saw.
fn unseen_rooms(md: &mut Markdown, r: &Results) {
    let u = &r.unseen_rooms;
    md.heading(2, "Unseen rooms — the shipped behaviours in arenas no choice saw (ours; not in the paper)");
    md.paragraph(&format!(
        "Every arena above is one of the paper's, and the ablation chose in them and in the rooms \
         from `room-{}` on. The {} rooms `room-0` … `room-{}` (`modrc_sim::rooms`; `modrc run --arena \
         room-N` drives any controller in one) are others, which no choice saw, each drawn from its seed: \
         a border of {}–{} × {}–{} m, {}–{} boxes and cylinders with at least {:.0} cm between any two and the \
         border (so every room is solvable; box sides ≥ {:.0} cm, since thinner boards seen end-on fall between \
         the eight rays for any controller), the red object somewhere, and a start at least {:.0} cm from it \
         facing anywhere. One run per room, sensor noise σ = {}, stopping at the first catch or after {}.",
        r.selection_seeds_from,
        u.rooms,
        u.rooms.saturating_sub(1),
        modrc_sim::rooms::WIDTH_RANGE.0,
        modrc_sim::rooms::WIDTH_RANGE.1,
        modrc_sim::rooms::HEIGHT_RANGE.0,
        modrc_sim::rooms::HEIGHT_RANGE.1,
        modrc_sim::rooms::OBSTACLES.0,
        modrc_sim::rooms::OBSTACLES.1,
        100.0 * modrc_sim::rooms::ROOM_GAP,
        100.0 * modrc_sim::rooms::MIN_BOX_SIDE,
        100.0 * modrc_sim::rooms::MIN_START_TO_TARGET,
        r.perturbation.sensor_noise,
        minutes_seconds(r.scale.reach_stop().limit_s())
    ));
    let rows: Vec<Vec<String>> = [
        ("RC method (default hierarchy)", &u.rc),
        ("RC method (the firmware's hierarchy)", &u.firmware),
        ("switch teacher (the demonstrator)", &u.switch_teacher),
        ("vector method (teachers)", &u.vector),
    ]
    .into_iter()
    .map(|(name, reach)| {
        let mut row = vec![name.to_string()];
        row.extend(reach_cells(&reach.summary));
        row
    })
    .collect();
    md.table(&["controller", "time", "distance m", "reached", "stalled runs", "collisions/run"], &rows);
    let oa_row = |name: &str, runs: &[RunMetrics]| {
        vec![
            name.to_string(),
            runs.iter().map(|m| m.collisions).sum::<usize>().to_string(),
            format!("{}/{}", runs.iter().filter(|m| m.collisions == 0).count(), runs.len()),
            runs.iter().filter(|m| m.stalled).count().to_string(),
            format!("{:.2}", runs.iter().map(|m| m.distance_m).sum::<f64>() / runs.len().max(1) as f64),
        ]
    };
    md.paragraph(&format!(
        "Fig. 5a's test in every room: the default hierarchy's OA module ({} recipe) and its teacher alone, {} \
         steps per room.",
        r.default_variant.oa_recipe.name(),
        r.scale.fig5_steps
    ));
    md.table(
        &["OA driven by", "collisions", "rooms without a collision", "stalled runs", "distance per run (m)"],
        &[oa_row("the learned module", &u.oa_module), oa_row("its teacher", &u.oa_teacher)],
    );
    // Paired over the rooms both reach, like Table I's scenario 1 (where the target is within reach).
    let both: Vec<(&RunMetrics, &RunMetrics)> =
        u.rc.runs.iter().zip(&u.vector.runs).filter(|(a, b)| a.catches > 0 && b.catches > 0).collect();
    let mean = |f: &dyn Fn(&(&RunMetrics, &RunMetrics)) -> Option<f64>| {
        both.iter().filter_map(f).sum::<f64>() / both.len().max(1) as f64
    };
    let vector_vs_rc = PairedTimes::of(both.iter().map(|(a, b)| (b.time_to_first_catch_s, a.time_to_first_catch_s)));
    md.paragraph(&format!(
        "The default hierarchy reached the red object in {} rooms and stalled in {}; the vector method reached it \
         in {} and stalled in {}. In the {} rooms both reach, the vector method took {} on average over \
         {:.2} m and the hierarchy {} over {:.2} m; the vector method was the faster in {} of them (its time \
         minus the hierarchy's, room by room: {}). (In the paper's Table I the vector method is faster in \
         scenario 1; see above for ours.)",
        u.rc.summary.success.display(),
        u.rc.summary.stalled_runs,
        u.vector.summary.success.display(),
        u.vector.summary.stalled_runs,
        both.len(),
        minutes_seconds(mean(&|(_, b)| b.time_to_first_catch_s)),
        mean(&|(_, b)| b.distance_to_first_catch_m),
        minutes_seconds(mean(&|(a, _)| a.time_to_first_catch_s)),
        mean(&|(a, _)| a.distance_to_first_catch_m),
        vector_vs_rc.a_faster,
        paired_difference(&vector_vs_rc)
    ));
    image(md, r, "unseen_room0", "An unseen room");
}

const FIG5A_COLUMNS: [&str; 6] = ["start", "steps", "collisions", "distance (m)", "stalled steps", "spinning steps"];

/// Whether the vector method is faster in scenario 1, as in the paper: on the mean (by a tenth,
/// [`faster`]) and seed by seed ([`faster_beyond_chance`]), with the magnitude beside the paper's.
fn scenario_1_verdict(t: &Table1) -> String {
    let (v1, rc1) = (t.vector_s1.time_s.mean, t.rc_s1.time_s.mean);
    let times = format!("{} against {}; the paper: 2m 3s against 4m 11s", minutes_seconds(v1), minutes_seconds(rc1));
    let paired = seed_by_seed(&t.vector_vs_rc_s1);
    let as_often = t.vector_s1.success.successes >= t.rc_s1.success.successes;
    match (faster(v1, rc1), as_often && faster_beyond_chance(&t.vector_vs_rc_s1)) {
        (true, true) => format!(
            "As in the paper, the vector method is faster in scenario 1 (nothing between robot and target; {times}). {paired}"
        ),
        (true, false) => format!(
            "As in the paper, the vector method is faster in scenario 1 on average ({times}), though not beyond \
             chance seed by seed. {paired}"
        ),
        (false, true) => format!(
            "As in the paper, the vector method is faster in scenario 1 beyond chance, but by far less ({times}): \
             by a few per cent, where the paper's took half the RC method's time. {paired} {}",
            paper_protocol_in_scenario_1(t)
        ),
        (false, false) => format!(
            "**Differs from the paper**: the vector method is not faster than the RC method in scenario 1 ({times}). \
             {paired} {}",
            paper_protocol_in_scenario_1(t)
        ),
    }
}

/// What the paper's Fig. 7 protocol, as written, does in scenario 1 against the vector method.
fn paper_protocol_in_scenario_1(t: &Table1) -> String {
    let (v1, p1) = (t.vector_s1.time_s.mean, t.paper_protocol_s1.time_s.mean);
    if t.paper_protocol_s1.success.fraction() == 0.0 {
        "The paper's Fig. 7 protocol as written does not reach the target there at all.".into()
    } else if faster(v1, p1) {
        format!(
            "The paper's Fig. 7 protocol as written is slower than the vector method there, as the paper's RC method \
             was: {} and {:.2} m against {} and {:.2} m.",
            minutes_seconds(p1),
            t.paper_protocol_s1.distance_m.mean,
            minutes_seconds(v1),
            t.vector_s1.distance_m.mean
        )
    } else {
        format!("The paper's Fig. 7 protocol as written is not slower there either ({}).", minutes_seconds(p1))
    }
}

/// Scenario 1 with the object elsewhere in the room: a table, and how often each method is faster.
fn scenario1_placements(md: &mut Markdown, r: &Results) {
    let rows = &r.scenario1_placements;
    if rows.is_empty() {
        return;
    }
    md.paragraph(&format!(
        "**Scenario 1 with the object elsewhere.** The paper does not give position 1's coordinates, so the same room \
         and start (camera facing the top border) are run with the red object at {} places, {} seeds each; the third \
         row is scenario 1 above. The camera sees ±49.75°, so an object at a larger bearing must be searched for.",
        rows.len(),
        r.seeds
    ));
    let cell = |s: &ReachSummary| format!("{} ({})", time_pm(&s.time_s), s.success.display());
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|p| {
            vec![
                format!("({}, {})", p.object_m[0], p.object_m[1]),
                format!("{:+.0}°", p.bearing_deg),
                cell(&p.rc),
                cell(&p.vector),
                cell(&p.switch_teacher),
                paired_cell(&p.vector_vs_rc),
            ]
        })
        .collect();
    md.table(
        &[
            "red object at (m)",
            "bearing at the start",
            "RC method",
            "vector method",
            "switch teacher (demonstrator)",
            "seeds the vector / RC method is the faster (sign test); vector − RC time, mean [95% interval]",
        ],
        &table,
    );
    md.paragraph(&placements_verdict(rows));
}

/// How many placements each method wins, counted two ways: by [`faster`] on mean times, and
/// beyond chance by the paired interval ([`faster_beyond_chance`], [`slower_beyond_chance`]). A
/// method that reaches the object in fewer runs wins neither way. The paper's shape holds if the
/// vector method wins more placements by the mean; the verdict says whether seed by seed too.
fn placements_verdict(rows: &[Scenario1Placement]) -> String {
    let as_often = |a: &ReachSummary, b: &ReachSummary| a.success.successes >= b.success.successes;
    let by_tenth = |a: &ReachSummary, b: &ReachSummary| as_often(a, b) && faster(a.time_s.mean, b.time_s.mean);
    let vector = rows.iter().filter(|p| by_tenth(&p.vector, &p.rc)).count();
    let rc = rows.iter().filter(|p| by_tenth(&p.rc, &p.vector)).count();
    let vector_beyond =
        rows.iter().filter(|p| as_often(&p.vector, &p.rc) && faster_beyond_chance(&p.vector_vs_rc)).count();
    let rc_beyond = rows.iter().filter(|p| as_often(&p.rc, &p.vector) && slower_beyond_chance(&p.vector_vs_rc)).count();
    let holds = "so the paper's shape — the vector method the faster where nothing stands in between — holds over \
                 the room";
    let shape = match (vector > rc, vector_beyond > rc_beyond) {
        (true, true) => format!("{holds} by both counts"),
        (true, false) => format!("{holds} by the mean, though not seed by seed"),
        (false, _) => "**differs from the paper**: over the room the vector method is not the faster".to_owned(),
    };
    format!(
        "The vector method is faster (by a tenth or more) in {vector} of the {} placements and the RC method in {rc}. \
         Seed by seed, faster beyond chance (the paired 95% interval wholly on one side of 0, reaching the object as \
         often): the vector method in {vector_beyond} and the RC method in {rc_beyond}; {shape}.",
        rows.len()
    )
}

/// Whether a mean time `a` is faster than `b`: by a tenth or more, since a fraction of a second on
/// half a minute is a tie.
fn faster(a: f64, b: f64) -> bool {
    a < 0.9 * b
}

/// Whether the vector method (`a` of `paired`) is the faster beyond chance: its time minus the RC
/// method's, on the seeds both reach the target, has a 95% confidence interval wholly below 0.
/// (The caller checks that it reaches the target as often.)
fn faster_beyond_chance(paired: &PairedTimes) -> bool {
    paired.difference_ci95_s[1] < 0.0
}

/// Whether the RC method (`b` of `paired`) is the faster beyond chance: the vector method's time
/// minus the RC method's has a 95% confidence interval wholly above 0.
fn slower_beyond_chance(paired: &PairedTimes) -> bool {
    paired.difference_ci95_s[0] > 0.0
}

/// `k / m (p = …); mean s [low, high]`: on how many seeds the vector and the RC method are the
/// faster, and the vector method's time minus the RC method's with its 95% interval.
fn paired_cell(paired: &PairedTimes) -> String {
    let [low, high] = paired.difference_ci95_s;
    let ci = if low.is_nan() {
        String::new()
    } else {
        format!("; {:+.1} s [{low:+.1}, {high:+.1}]", paired.difference_s.mean)
    };
    format!("{} / {} ({}){ci}", paired.a_faster, paired.b_faster, p_value(paired.sign_test_p))
}

/// A sentence comparing the vector method with the RC method seed by seed (the same start pose and
/// sensor noise for both).
fn seed_by_seed(paired: &PairedTimes) -> String {
    let lead = match paired.difference_s.count {
        0 => String::new(),
        1 => format!(
            "; on the one seed both reach the target the vector method's time minus the RC method's is {}",
            paired_difference(paired)
        ),
        both => format!(
            "; on the {both} seeds both reach the target the vector method's time minus the RC method's is {}",
            paired_difference(paired)
        ),
    };
    format!(
        "Seed by seed (the same start pose and sensor noise for both), the vector method is the faster in {} of {} \
         runs and the RC method in {} (two-sided sign test, {}){lead}.",
        paired.a_faster,
        paired.seeds,
        paired.b_faster,
        p_value(paired.sign_test_p)
    )
}

/// `mean ± sd s (95% confidence interval of the mean: low to high s)` of `paired`'s differences;
/// `x s` for one, `—` for none.
fn paired_difference(paired: &PairedTimes) -> String {
    let [low, high] = paired.difference_ci95_s;
    match paired.difference_s.count {
        0 => "—".into(),
        1 => format!("{:.1} s", paired.difference_s.mean),
        _ => format!(
            "{} s (95% confidence interval of the mean: {low:.1} to {high:.1} s)",
            paired.difference_s.display(1)
        ),
    }
}

/// The report's paragraph on the distance sensors, for the model `sensors`.
fn sensors_paragraph(sensors: SensorModel) -> &'static str {
    match sensors {
        SensorModel::SingleRay => {
            "**Distance sensors**: the paper's, eight single rays (`--sensors single-ray`). A 2 cm board's tip ahead \
             of the robot and 1–2 cm off its axis falls between them; `--sensors lobe` runs everything with beams \
             that see it (`docs/oa-teacher.md`)."
        }
        SensorModel::Cone => {
            "**Distance sensors**: not the paper's single rays but 7-ray cones over ±10°, each reading the mean of its \
             rays (`--sensors cone`)."
        }
        SensorModel::Lobe => {
            "**Distance sensors**: not the paper's single rays but lobes, each the nearest surface among 9 rays over \
             ±30° whose reach falls from 80 cm on the axis to 16 cm at the edge (`--sensors lobe`; the paper's \
             model is `--sensors single-ray`, the default). Demonstrations, DAgger rounds and every run use them."
        }
        SensorModel::FrontStrip => {
            "**Distance sensors**: the paper's single rays, but the forward one reads the nearest surface in the \
             strip the body sweeps driving straight ahead (9 parallel rays across its 7.4 cm; `--sensors \
             front-strip`). Demonstrations, DAgger rounds and every run use them, and the wall follower follows \
             walls from ≈ 23 cm with them instead of ≈ 19 cm (`WallFollowerParams::WIDE_FOLLOW_GATE`)."
        }
    }
}

/// `why`, where it holds: an explanation that blames the paper's single rays, or nothing with beams.
fn with_single_rays(sensors: SensorModel, why: &str) -> &str {
    if sensors == SensorModel::SingleRay {
        why
    } else {
        ""
    }
}

/// ` N of <module>'s collisions are on the thin boards (…)`, with why for the paper's single rays,
/// or nothing if it touched none.
fn on_thin_boards(
    module: &str,
    touched: &BTreeMap<String, usize>,
    thin_boards: &[String],
    sensors: SensorModel,
) -> String {
    let on_boards: usize = thin_boards.iter().filter_map(|b| touched.get(b)).sum();
    if on_boards == 0 {
        return String::new();
    }
    let why = with_single_rays(
        sensors,
        ": seen head-on, a board's tip falls between the eight single rays, and every OA teacher touches it there \
         too (`docs/oa-teacher.md`)",
    );
    format!(
        " {on_boards} of {module}'s collisions are on the boards thinner than {:.0} cm ({}){why}.",
        100.0 * modrc_sim::rooms::MIN_BOX_SIDE,
        thin_boards.iter().map(|b| format!("`{b}`")).collect::<Vec<_>>().join(", ")
    )
}

/// How Fig. 5a's runs drove over their starts: `without a collision, 0 stalled steps and 23.0 m`,
/// or `with 2 collisions (small-box 2), …`.
fn drives(runs: &[RunMetrics], touched: &BTreeMap<String, usize>) -> String {
    let collisions = match runs.iter().map(|m| m.collisions).sum::<usize>() {
        0 => "without a collision".to_owned(),
        n => format!("with {n} collisions ({})", by_obstacle(touched)),
    };
    format!(
        "{collisions}, {} stalled steps and {:.1} m",
        runs.iter().map(|m| m.stalled_steps).sum::<usize>(),
        runs.iter().map(|m| m.distance_m).sum::<f64>()
    )
}

/// Fig. 5a's subsection for the exploring recipe with other inputs: a row per inputs beside the
/// paper's, then the last inputs' runs in full.
fn fig5a_inputs(md: &mut Markdown, r: &Results) {
    let Some(last) = r.fig5a_inputs.last() else { return };
    md.heading(3, "The same with other inputs: readings mapped at the follow gate, and small input weights");
    let map = r.fig5a_inputs.iter().find_map(|row| match row.input_map {
        InputMap::Linear => None,
        InputMap::NearBand { centre, width, mix } => {
            Some(format!("`{mix} · 255 · σ((r − {centre}) / {width}) + {} · r` (σ the logistic function)", 1.0 - mix))
        }
    });
    let paper_magnitude = OaInputs::PAPER.magnitude_or_paper();
    md.paragraph(&format!(
        "The exploring recipe on the same demonstration, reservoir, noise and DAgger runs, with two changes to how \
         its readings enter the reservoir, alone and together. The **follow-gate map** turns each raw reading `r` \
         into {} before eq. (5): a step at the wall follower's follow gate, which spreads out the band where the \
         teacher starts to follow a wall (`--input-map follow-gate`). **Small input weights** are ±{} instead of \
         the paper's ±{paper_magnitude} (`--input-magnitude`), which keeps the reservoir close to linear in its \
         inputs. The modules of the other seeds are trained on the same demonstrations as above.",
        map.as_deref().unwrap_or("itself"),
        OaInputs::SMALL_WEIGHTS.magnitude_or_paper(),
    ));
    let describe = |input_map: InputMap, magnitude: f32| {
        let map = if input_map == InputMap::Linear { "raw readings" } else { "follow-gate map" };
        format!("{map}, input weights ±{magnitude}")
    };
    let row = |inputs: String, runs: &[RunMetrics], over: &[RecipeSeedFig5a]| {
        let per_start: Vec<String> = runs.iter().map(|m| m.collisions.to_string()).collect();
        vec![
            inputs,
            per_start.join(", "),
            runs.iter().map(|m| m.stalled_steps).sum::<usize>().to_string(),
            format!("{:.1}", runs.iter().map(|m| m.distance_m).sum::<f64>()),
            format!("{} of {}", over.iter().filter(|x| x.collisions == 0).count(), over.len()),
            over.iter().map(|x| x.collisions).sum::<usize>().to_string(),
        ]
    };
    let mut rows = vec![row(
        describe(InputMap::Linear, paper_magnitude) + " (above)",
        &r.fig5a_exploring,
        &r.fig5a_exploring_over_seeds,
    )];
    rows.extend(
        r.fig5a_inputs
            .iter()
            .map(|x| row(describe(x.input_map, x.input_magnitude), &x.exploring, &x.exploring_over_seeds)),
    );
    md.table(
        &[
            "inputs",
            "collisions per start",
            "stalled steps",
            "distance (m)",
            "modules of the other seeds without a collision",
            "their collisions",
        ],
        &rows,
    );
    let verdict = match last.collisions() {
        0 => "As in the paper's Fig. 5a",
        _ => "**Differs from the paper**",
    };
    md.paragraph(&format!(
        "{verdict}: with both changes the module drives {} over the 4 starts (table below). The hierarchy's first \
         layer keeps the paper's inputs: over a first layer with both changes, measured at the paper's size on \
         pipeline seeds 1–5, the hierarchy reached scenario 2's object in 1.6 to 2 times the time on four of them, \
         and the vector method's lead in scenario 1 held beyond chance on one seed of the five (three with the \
         paper's inputs; `docs/oa-teacher.md`).",
        drives(&last.exploring, &last.exploring_touched),
    ));
    md.table(&FIG5A_COLUMNS, &fig5a_rows(&last.exploring));
    if !last.exploring_over_seeds.is_empty() {
        let key = format!("fig5a_inputs[{}].exploring_over_seeds", r.fig5a_inputs.len() - 1);
        md.paragraph(&over_seeds(&last.exploring_over_seeds, &key));
    }
    image(
        md,
        r,
        FOLLOW_GATE_SMALL_WEIGHTS_PLOT,
        "Fig. 5a, exploring recipe on mapped readings with small input weights",
    );
}

/// Fig. 5a's subsection with lobe sensors: both recipes recorded, trained and run with them.
fn fig5a_with_lobes(md: &mut Markdown, r: &Results, lobe: &Fig5aWithSensors) {
    md.heading(3, "The same with lobe sensors, which see a board's tip");
    md.paragraph(&format!(
        "Each of the eight sensors the nearest surface in a lobe of 9 rays over ±30° whose reach falls from 80 cm on \
         the axis to 16 cm at the edge (`--sensors lobe`; a sensor model beyond the paper's), for the demonstrations, \
         the DAgger rounds and these runs alike; the rest of this reproduction keeps its own sensors. Over the same 4 \
         starts the paper's recipe drives {} (table), the exploring recipe {}.",
        drives(&lobe.paper, &lobe.paper_touched),
        drives(&lobe.exploring, &lobe.exploring_touched),
    ));
    md.table(&FIG5A_COLUMNS, &fig5a_rows(&lobe.paper));
    if !lobe.exploring_over_seeds.is_empty() {
        md.paragraph(&over_seeds(&lobe.exploring_over_seeds, "fig5a_lobe.exploring_over_seeds"));
    }
    image(md, r, "fig5a_oa_lobe", "Fig. 5a with lobe sensors, the paper's recipe");
}

/// What Fig. 5a's exploring module owes to its seed: the collisions of the recipe's modules
/// recorded and trained with other seeds (`key` in `results.json`), their median and how many
/// drove without one.
fn over_seeds(rows: &[RecipeSeedFig5a], key: &str) -> String {
    let listed: Vec<String> = rows.iter().map(|r| r.collisions.to_string()).collect();
    let mut sorted: Vec<usize> = rows.iter().map(|r| r.collisions).collect();
    sorted.sort_unstable();
    let median = match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2] as f64,
        n => (sorted[n / 2 - 1] + sorted[n / 2]) as f64 / 2.0,
    };
    let clean = sorted.iter().filter(|&&n| n == 0).count();
    let stalling = rows.iter().filter(|r| r.stalled_steps > 0).count();
    format!(
        "**One seed, one draw.** The seed decides the demonstration, the reservoir, the `y_prev` noise and the \
         DAgger runs. Recorded and trained again with {n} other seeds (`{key}`), the recipe's \
         modules collide {} times over the same 4 starts: median {median}, {clean} of {n} without a collision; \
         modules with stalled steps: {stalling} of {n}.",
        listed.join(", "),
        n = rows.len(),
    )
}

/// `board-west 1, small-box 2`, or `none`.
fn by_obstacle(touched: &BTreeMap<String, usize>) -> String {
    if touched.is_empty() {
        return "none".into();
    }
    touched.iter().map(|(name, n)| format!("{name} {n}")).collect::<Vec<_>>().join(", ")
}

/// One Fig. 5a table row per start.
fn fig5a_rows(runs: &[RunMetrics]) -> Vec<Vec<String>> {
    runs.iter()
        .enumerate()
        .map(|(i, m)| {
            vec![
                (i + 1).to_string(),
                m.steps.to_string(),
                m.collisions.to_string(),
                format!("{:.2}", m.distance_m),
                m.stalled_steps.to_string(),
                m.spinning_steps.to_string(),
            ]
        })
        .collect()
}

/// The red period started at other times than the paper's: who catches, and where they miss.
fn red_period_starts_paragraph(r: &Results) -> String {
    let RedPeriodStarts { starts, rc, switch_teacher } = &r.red_period_starts;
    let seconds = |step: u64| step as f64 * CONTROL_STEP_S;
    let (first, last) = (starts.first().copied().unwrap_or(0), starts.last().copied().unwrap_or(0));
    let caught = |runs: &[PhaseMetrics]| {
        let missed: Vec<String> = starts
            .iter()
            .zip(runs)
            .filter(|(_, p)| p.catches == 0)
            .map(|(&s, _)| format!("{:.0}", seconds(s)))
            .collect();
        let n = runs.len();
        match missed.len() {
            0 => format!("{n}/{n}"),
            m => format!("{}/{n} (none when it starts after {} s)", n - m, missed.join(", ")),
        }
    };
    format!(
        "**When the red period starts elsewhere.** The paper's starts after 1164 samples, when a robot going round \
         the room is at one point of its loop, and whether the object comes into view in the samples it stays \
         depends on that point. So the same seeds were run again, seed k's red period starting after {first} + \
         {}·k samples ({} to {}, about one loop of the room) and as long as the paper's. The default hierarchy \
         catches in {}; the switch teacher in {}.",
        starts.get(1).map_or(0, |s| s - first),
        minutes_seconds(seconds(first)),
        minutes_seconds(seconds(last)),
        caught(rc),
        caught(switch_teacher),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sensors_paragraph_names_its_flag_and_reads_cleanly() {
        for sensors in <SensorModel as clap::ValueEnum>::value_variants() {
            let text = sensors_paragraph(*sensors);
            assert!(text.contains(&format!("`--sensors {}", sensors.name())), "{text}");
            assert!(!text.contains("  "), "a run of spaces: {text}");
        }
    }

    fn rows(collisions: &[usize], stalled: &[usize]) -> Vec<RecipeSeedFig5a> {
        (0..)
            .zip(collisions.iter().zip(stalled))
            .map(|(seed, (&collisions, &stalled_steps))| RecipeSeedFig5a {
                seed,
                collisions,
                stalled_steps,
                distance_m: 1.0,
            })
            .collect()
    }

    #[test]
    fn the_spread_over_seeds_lists_in_seed_order_with_the_median_and_the_clean_and_stalling_counts() {
        let even = over_seeds(&rows(&[4, 0, 7, 1], &[0, 3, 0, 0]), "k");
        assert!(even.contains("collide 4, 0, 7, 1 times"), "{even}");
        assert!(even.contains("median 2.5, 1 of 4 without a collision"), "{even}");
        assert!(even.contains("stalled steps: 1 of 4."), "{even}");
        let odd = over_seeds(&rows(&[9, 0, 3], &[0, 0, 0]), "k");
        assert!(odd.contains("median 3, 1 of 3"), "{odd}");
    }

    fn reach(successes: usize, time_s: f64) -> ReachSummary {
        ReachSummary::uniform(successes, time_s, 0)
    }

    fn placement(rc: ReachSummary, vector: ReachSummary) -> Scenario1Placement {
        paired_placement(rc, vector, PairedTimes::of([]))
    }

    fn paired_placement(rc: ReachSummary, vector: ReachSummary, vector_vs_rc: PairedTimes) -> Scenario1Placement {
        Scenario1Placement {
            object_m: [0.0, 0.0],
            bearing_deg: 0.0,
            rc,
            vector,
            switch_teacher: reach(20, 30.0),
            vector_vs_rc,
        }
    }

    fn split(vector_faster: usize, rc_faster: usize) -> PairedTimes {
        let vector_first = (0..vector_faster).map(|_| (Some(1.0), Some(2.0)));
        PairedTimes::of(vector_first.chain((0..rc_faster).map(|_| (Some(2.0), Some(1.0)))))
    }

    fn table_1(vector_s1_s: f64, rc_s1_s: f64, vector_vs_rc_s1: PairedTimes) -> Table1 {
        Table1 {
            rc_s1: reach(20, rc_s1_s),
            rc_s2: reach(20, 60.0),
            vector_s1: reach(20, vector_s1_s),
            vector_s2: reach(1, 480.0),
            vector_modules_s1: reach(20, 30.0),
            vector_modules_s2: reach(0, 0.0),
            paper_protocol_s1: reach(20, 100.0),
            paper_protocol_s2: reach(0, 0.0),
            switch_teacher_s1: reach(20, 30.0),
            switch_teacher_s2: reach(20, 60.0),
            vector_vs_rc_s1,
            vector_vs_rc_s2: split(0, 20),
        }
    }

    #[test]
    fn scenario_1_is_the_vector_methods_by_the_mean_and_seed_by_seed() {
        let verdict = |v: f64, rc: f64, paired: PairedTimes| scenario_1_verdict(&table_1(v, rc, paired));
        let both = verdict(20.0, 30.0, split(18, 2));
        assert!(both.starts_with("As in the paper, the vector method is faster in scenario 1 (nothing"), "{both}");
        let mean_only = verdict(20.0, 30.0, split(11, 9));
        assert!(mean_only.contains("on average (0m 20s against 0m 30s; the paper"), "{mean_only}");
        assert!(mean_only.contains("not beyond chance seed by seed"), "{mean_only}");
        let seeds_only = verdict(30.0, 31.0, split(17, 3));
        assert!(seeds_only.contains("beyond chance, but by far less (0m 30s against 0m 31s"), "{seeds_only}");
        assert!(seeds_only.contains("protocol as written is slower"), "{seeds_only}");
        let neither = verdict(30.0, 31.0, split(12, 8));
        assert!(neither.starts_with("**Differs from the paper**"), "{neither}");
        assert!(verdict(30.0, 31.0, split(3, 17)).starts_with("**Differs"), "the RC method's lead");
        let mut fewer = table_1(30.0, 31.0, split(17, 3));
        fewer.vector_s1.success.successes = 19;
        assert!(scenario_1_verdict(&fewer).starts_with("**Differs"), "a lead in time, but the target missed once");
    }

    #[test]
    fn a_lead_seed_by_seed_needs_an_interval_below_zero() {
        // split(k, m): differences of −1 s on k seeds and +1 s on m, so the mean is (m − k) / n.
        assert!(faster_beyond_chance(&split(15, 5)), "mean −0.5 s, interval −0.92 to −0.08 s");
        assert!(!faster_beyond_chance(&split(13, 7)), "mean −0.3 s, interval −0.75 to +0.15 s");
        assert!(!faster_beyond_chance(&split(5, 15)), "the RC method's lead");
        assert!(!faster_beyond_chance(&split(1, 0)), "one seed has no interval");
        let line = seed_by_seed(&split(15, 5));
        assert!(
            line.contains("faster in 15 of 20 runs and the RC method in 5 (two-sided sign test, p = 0.041)"),
            "{line}"
        );
        assert!(line.contains("is -0.5 ± 0.9 s (95% confidence interval of the mean: -0.9 to -0.1 s)"), "{line}");
        assert_eq!(paired_cell(&split(15, 5)), "15 / 5 (p = 0.041); -0.5 s [-0.9, -0.1]");
    }

    #[test]
    fn a_placement_is_won_by_a_tenth_of_the_time_and_never_by_reaching_the_object_less_often() {
        let rows = [
            placement(reach(20, 30.0), reach(20, 20.0)),
            placement(reach(20, 30.0), reach(20, 28.0)),
            placement(reach(19, 10.0), reach(20, 30.0)),
            placement(reach(20, 10.0), reach(20, 30.0)),
        ];
        let verdict = placements_verdict(&rows);
        assert!(
            verdict.contains("faster (by a tenth or more) in 1 of the 4 placements and the RC method in 1"),
            "{verdict}"
        );
        assert!(verdict.contains("**differs from the paper**"), "{verdict}");
        assert!(placements_verdict(&rows[..2]).contains("paper's shape"), "a win and a tie");
    }

    #[test]
    fn placements_are_also_counted_seed_by_seed_each_way() {
        let rows = [
            paired_placement(reach(20, 31.0), reach(20, 30.0), split(17, 3)),
            paired_placement(reach(20, 30.0), reach(20, 20.0), split(18, 2)),
            paired_placement(reach(20, 9.0), reach(20, 9.5), split(2, 18)),
            paired_placement(reach(20, 9.0), reach(19, 8.0), split(17, 2)),
            paired_placement(reach(20, 30.0), reach(20, 30.0), split(11, 9)),
        ];
        let verdict = placements_verdict(&rows);
        assert!(verdict.contains("in 1 of the 5 placements and the RC method in 0."), "{verdict}");
        assert!(verdict.contains("the vector method in 2 and the RC method in 1; so"), "{verdict}");
        assert!(verdict.ends_with("holds over the room by both counts."), "{verdict}");
        let against = [rows[1].clone(), rows[2].clone(), rows[2].clone()];
        let verdict = placements_verdict(&against);
        assert!(verdict.contains("the vector method in 1 and the RC method in 2"), "{verdict}");
        assert!(verdict.ends_with("by the mean, though not seed by seed."), "{verdict}");
    }
}
