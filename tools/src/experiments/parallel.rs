//! Independent runs in parallel (rayon) with an optional progress bar (indicatif).
//!
//! Results come back in input order whatever the scheduling, so a sweep is as deterministic as
//! each of its runs.

use indicatif::ProgressBar;
use rayon::prelude::*;

/// Maps `run` over `items` on rayon's pool, in input order, ticking `bar` once per item.
pub fn map_ordered<T, R, F>(items: &[T], bar: &ProgressBar, run: F) -> Vec<R>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync + Send,
{
    let out = items
        .par_iter()
        .map(|item| {
            let r = run(item);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_input_order() {
        let items: Vec<u64> = (0..100).collect();
        let out = map_ordered(&items, &ProgressBar::hidden(), |&i| i * i);
        assert_eq!(out, items.iter().map(|i| i * i).collect::<Vec<_>>());
    }
}
