//! Closed-loop experiments of the paper: `modrc run` (one controller in one arena) and
//! `modrc reproduce` (Fig. 5, 8–10 and Table I end to end, with report, plots and JSON).
//!
//! | module | what |
//! |---|---|
//! | [`closed_loop`] | the agents (teachers, modules, hierarchy, vector method) and one episode |
//! | [`metrics`] | collisions, catches, distance, time to target, stalls and spins of a run |
//! | [`pipeline`] | record → train OA, GS → train the S&CM with a variant of Fig. 7 |
//! | [`stats`] | mean ± sd and success rates over seeds |
//! | [`parallel`] | independent runs on both cores, in order, with progress |
//! | [`evaluate`] | one agent over many seeds, Table I's summaries |
//! | [`red_period`] | Fig. 8/9 measured: before, during, after the red period |
//! | [`figures`] | arenas and episodes as the paper's figures |
//! | [`ablation`] | the S&CM constructions Fig. 7 leaves open: variants, runs, scores, finalists |
//! | [`reproduce`], [`report_md`] | `modrc reproduce` and its `report.md` |
//! | [`commands`] | the `run` and `reproduce` subcommands' arguments |

pub mod ablation;
pub mod closed_loop;
pub mod commands;
pub mod evaluate;
pub mod figures;
pub mod metrics;
pub mod parallel;
pub mod pipeline;
pub mod red_period;
pub mod report_md;
pub mod reproduce;
pub mod stats;
