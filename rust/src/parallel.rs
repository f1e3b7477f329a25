//! The parallel map over the runs of a [`Study`] (feature `parallel`): rayon, a pool of the
//! requested size, results in run order. Each run depends only on `(seed, index)`, so the
//! output is identical for any thread count or split of the index range.

use nalgebra::RealField;
use rayon::prelude::*;

use crate::monte_carlo::{Outcome, Study};

/// Runs `study` for the indices `start..stop` on `threads` threads (`None`: all cores).
pub fn run_batch<T>(
    study: &Study<T>,
    start: u64,
    stop: u64,
    threads: Option<usize>,
) -> Result<Vec<Outcome<T>>, rayon::ThreadPoolBuildError>
where
    T: RealField + Copy + Send + Sync,
{
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build()?;
    Ok(pool.install(|| {
        (start..stop)
            .into_par_iter()
            .map(|i| study.run(i))
            .collect()
    }))
}
