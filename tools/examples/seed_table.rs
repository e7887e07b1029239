//! How much of one `reproduce` holds on other pipeline seeds? This reads the `results.json` of
//! several runs (one per `--seed`) and prints `docs/oa-teacher.md`'s per-seed tables: what each
//! seed ships and how it does on the held-out runs, then scenario 1 seed by seed (the paired
//! vector − RC times at position 1 and at each of the six placements).
//!
//! ```text
//! for n in 1 2 3 4 5; do modrc reproduce --seed $n --out out-$n; done    # ≈ 8 min each
//! cargo run --release -p modrc-tools --example seed_table -- out-1 out-2 out-3 out-4 out-5
//! ```

use std::error::Error;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use serde_json::Value;

type Result<T> = std::result::Result<T, Box<dyn Error>>;

/// The value at `path` below `v`, or an error naming the path.
fn at<'a>(v: &'a Value, path: &[&str]) -> Result<&'a Value> {
    path.iter()
        .try_fold(v, |v, key| v.get(key).ok_or_else(|| format!("results.json lacks `{}`", path.join(".")).into()))
}

fn number(v: &Value, path: &[&str]) -> Result<f64> {
    at(v, path)?.as_f64().ok_or_else(|| format!("`{}` is not a number", path.join(".")).into())
}

fn text<'a>(v: &'a Value, path: &[&str]) -> Result<&'a str> {
    at(v, path)?.as_str().ok_or_else(|| format!("`{}` is not a string", path.join(".")).into())
}

fn flag(v: &Value, path: &[&str]) -> Result<bool> {
    at(v, path)?.as_bool().ok_or_else(|| format!("`{}` is not true or false", path.join(".")).into())
}

fn list<'a>(v: &'a Value, path: &[&str]) -> Result<&'a [Value]> {
    at(v, path)?.as_array().map(Vec::as_slice).ok_or_else(|| format!("`{}` is not a list", path.join(".")).into())
}

/// "31 s" under a minute, else "2m 17s".
fn time(seconds: f64) -> String {
    if seconds < 59.5 {
        format!("{seconds:.0} s")
    } else {
        modrc_tools::report::minutes_seconds(seconds)
    }
}

/// "successes/trials" of a `SuccessRate`.
fn rate(v: &Value) -> Result<String> {
    Ok(format!("{}/{}", number(v, &["successes"])?, number(v, &["trials"])?))
}

/// Runs (a list of `RunMetrics` or `PhaseMetrics`) with at least one catch.
fn caught(runs: &[Value]) -> Result<usize> {
    runs.iter().try_fold(0, |n, m| Ok(n + usize::from(number(m, &["catches"])? > 0.0)))
}

/// Runs (a list of `RunMetrics`) that stalled.
fn stalled(runs: &[Value]) -> Result<usize> {
    runs.iter().try_fold(0, |n, m| Ok(n + usize::from(flag(m, &["stalled"])?)))
}

/// Of a Fig. 5a entry's `exploring_over_seeds`: the modules without a collision, and all of them.
fn clean_over_seeds(entry: &Value) -> Result<(usize, usize)> {
    let modules = list(entry, &["exploring_over_seeds"])?;
    let clean: Result<usize> =
        modules.iter().try_fold(0, |n, m| Ok(n + usize::from(number(m, &["collisions"])? == 0.0)));
    Ok((clean?, modules.len()))
}

fn count(runs: &[Value], key: &str) -> Result<f64> {
    runs.iter().try_fold(0.0, |n, m| Ok(n + number(m, &[key])?))
}

/// The 95% interval of a `PairedTimes`' vector − RC difference, seconds.
fn interval(p: &Value) -> Result<(f64, f64)> {
    let bound = |i: usize| p["difference_ci95_s"].get(i).and_then(Value::as_f64);
    bound(0).zip(bound(1)).ok_or_else(|| "`difference_ci95_s` is not a pair of numbers".into())
}

/// "−1.1 [−1.8, −0.4]" of a `PairedTimes`.
fn paired(p: &Value) -> Result<String> {
    let (lo, hi) = interval(p)?;
    Ok(format!("{:+.1} [{lo:+.1}, {hi:+.1}]", number(p, &["difference_s", "mean"])?).replace('-', "−"))
}

/// "12 / 8 (p = 0.50)": the seeds each method wins, and the sign test, as `report.md` writes them.
fn sign_test(p: &Value) -> Result<String> {
    let p_text = modrc_tools::report::p_value(number(p, &["sign_test_p"])?);
    Ok(format!("{} / {} ({p_text})", number(p, &["a_faster"])?, number(p, &["b_faster"])?))
}

/// Which method, if either, is the faster beyond chance: the paired interval on one side of 0.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Faster {
    Vector,
    Rc,
    Neither,
}

impl Faster {
    fn of(p: &Value) -> Result<Self> {
        let (lo, hi) = interval(p)?;
        Ok(if hi < 0.0 {
            Self::Vector
        } else if lo > 0.0 {
            Self::Rc
        } else {
            Self::Neither
        })
    }

    fn name(self) -> &'static str {
        match self {
            Self::Vector => "vector",
            Self::Rc => "RC",
            Self::Neither => "neither",
        }
    }
}

struct Seed {
    name: String,
    results: Value,
}

fn load(dir: &Path) -> Result<Seed> {
    let path = dir.join("results.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let results: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let name = match results.get("pipeline_seed").and_then(Value::as_u64) {
        Some(seed) => seed.to_string(),
        None => dir.display().to_string(),
    };
    Ok(Seed { name, results })
}

fn shipped_row(s: &Seed) -> Result<String> {
    let r = &s.results;
    let (t, fw) = (at(r, &["table1"])?, at(r, &["firmware"])?);
    let red = list(r, &["red_period_over_seeds"])?;
    let red_from_starts = list(r, &["red_period_starts", "rc"])?;
    let risky = list(r, &["risky", "rc"])?;
    let rooms = |who: &str| -> Result<String> {
        let summary = at(r, &["unseen_rooms", who, "summary"])?;
        Ok(format!("{}, {}", rate(at(summary, &["success"])?)?, number(summary, &["stalled_runs"])?))
    };
    let candidate = list(r, &["firmware_round"])?
        .iter()
        .position(|row| row["variant"] == fw["variant"])
        .map_or("—".into(), |i| (i + 1).to_string());
    Ok(format!(
        "| {} | {} | {} | {}, {} | {}/{}, {}; {}/{} | {}/{}, {} | {} | {}; {}, {}; {}; {} |",
        s.name,
        text(r, &["default_variant", "name"])?,
        number(r, &["default_variant", "dagger_rounds"])?,
        time(number(t, &["rc_s1", "time_s", "mean"])?),
        time(number(t, &["rc_s2", "time_s", "mean"])?),
        caught(red)?,
        red.len(),
        count(red, "collisions")?,
        caught(red_from_starts)?,
        red_from_starts.len(),
        caught(risky)?,
        risky.len(),
        stalled(risky)?,
        rooms("rc")?,
        candidate,
        time(number(fw, &["scenario1", "time_s", "mean"])?),
        time(number(fw, &["scenario2", "time_s", "mean"])?),
        rate(at(fw, &["risky", "success"])?)?,
        rooms("firmware")?,
    ))
}

fn scenario1_row(s: &Seed) -> Result<String> {
    let r = &s.results;
    let t = at(r, &["table1"])?;
    let position1 = at(t, &["vector_vs_rc_s1"])?;
    let placements = list(r, &["scenario1_placements"])?;
    let (mut means, mut faster) = (vec![], vec![]);
    for x in placements {
        let p = at(x, &["vector_vs_rc"])?;
        let bearing = number(x, &["bearing_deg"])?;
        means.push(format!("{:+.1} ({bearing:+.0}°)", number(p, &["difference_s", "mean"])?).replace('-', "−"));
        faster.push(Faster::of(p)?);
    }
    let leads = |who: Faster| faster.iter().filter(|&&f| f == who).count();
    let (vector, rc) = (leads(Faster::Vector), leads(Faster::Rc));
    Ok(format!(
        "| {} | {:.1}, {:.1} | {} | {} | {} | {} | {vector}, {rc} |",
        s.name,
        number(t, &["rc_s1", "time_s", "mean"])?,
        number(t, &["vector_s1", "time_s", "mean"])?,
        sign_test(position1)?,
        paired(position1)?,
        Faster::of(position1)?.name(),
        means.join(", "),
    ))
}

fn main() -> Result<()> {
    let dirs: Vec<String> = std::env::args().skip(1).collect();
    if dirs.is_empty() {
        return Err("usage: seed_table OUT_DIR... (each the --out of one `modrc reproduce`)".into());
    }
    let seeds = dirs.iter().map(|d| load(Path::new(d))).collect::<Result<Vec<_>>>()?;

    let mut out = String::new();
    writeln!(out, "| seed | shipped | DAgger rounds | scenario 1, 2 (RC) | red periods: caught, collisions; caught from other starts | risky: caught, stalled | rooms: reached, stalled | the firmware's: candidate; scenario 1, 2; risky caught; rooms: reached, stalled |")?;
    writeln!(out, "|---|---|---|---|---|---|---|---|")?;
    for s in &seeds {
        writeln!(out, "{}", shipped_row(s)?)?;
    }
    writeln!(out)?;
    writeln!(out, "| seed | position 1: RC, vector (mean s) | seeds won: vector / RC | vector − RC, s: mean [95% interval] | faster beyond chance | vector − RC at each placement, s (bearing) | placements faster beyond chance: vector, RC |")?;
    writeln!(out, "|---|---|---|---|---|---|---|")?;
    for s in &seeds {
        writeln!(out, "{}", scenario1_row(s)?)?;
    }
    writeln!(out)?;
    for s in &seeds {
        let modules = list(&s.results, &["fig5a_exploring_over_seeds"])?;
        let collisions: Vec<String> =
            modules.iter().map(|m| number(m, &["collisions"]).map(|c| c.to_string())).collect::<Result<_>>()?;
        let shipped = count(list(&s.results, &["fig5a_exploring"])?, "collisions")?;
        writeln!(
            out,
            "seed {}: Fig. 5a collisions of the shipped exploring OA module {shipped}, of the recipe's other seeds {}",
            s.name,
            collisions.join(", ")
        )?;
        // Fig. 5a again with other inputs (the follow-gate map and small weights), where recorded.
        for row in s.results.get("fig5a_inputs").and_then(Value::as_array).map_or(&[][..], Vec::as_slice) {
            let (clean, modules) = clean_over_seeds(row)?;
            let map = if at(row, &["input_map"])? == "Linear" { "raw readings" } else { "the follow-gate map" };
            writeln!(
                out,
                "seed {}: with {map} and input weights ±{}, the exploring recipe {}, its other seeds {clean} of {modules} without a collision",
                s.name,
                number(row, &["input_magnitude"])?,
                count(list(row, &["exploring"])?, "collisions")?,
            )?;
        }
        // Fig. 5a again with other sensors (lobes), where the run recorded it.
        if let Some(other) = s.results.get("fig5a_lobe").filter(|v| !v.is_null()) {
            let (clean, modules) = clean_over_seeds(other)?;
            writeln!(
                out,
                "seed {}: with {} sensors, the paper's recipe {}, the exploring recipe {}, its other seeds {clean} of {modules} without a collision",
                s.name,
                text(other, &["sensors"])?,
                count(list(other, &["paper"])?, "collisions")?,
                count(list(other, &["exploring"])?, "collisions")?,
            )?;
        }
    }
    // A closed pipe (`| head`) is the reader's choice, not an error.
    match std::io::stdout().write_all(out.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}
