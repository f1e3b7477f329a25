//! The parallel map over the runs of a [`Study`] (feature `parallel`): rayon, a pool of the
//! requested size, results in run order. Each run depends only on `(seed, index)`, so the
//! output is identical for any thread count or split of the index range.

use nalgebra::RealField;
use rayon::prelude::*;

use crate::monte_carlo::{Outcome, Study};

/// Runs `study` for the indices `start..stop` on `threads` threads (`None`: all cores);
/// once `halt()` says so, the runs in flight stop within 1024 steps and the rest at their
/// first ([`Failure::Stopped`](crate::closed_loop::Failure::Stopped)).
///
/// # Errors
/// The thread pool could not be built.
///
/// # Examples
/// ```
/// use geosmc::{monte_carlo::{Draw, Spread, Study}, parallel::run_batch, AnyController, Inertia, Options, Profile};
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let study = Study::new(m, AnyController::table1("gsmc", m).unwrap(),
///     Spread::new(Draw::Uniform, Draw::Uniform)?, Profile::constant(Vector3::zeros())?,
///     Options::new(1e-2, 10)?, 0);
/// let one = run_batch(&study, 0, 4, Some(1), &|| false).unwrap();
/// let two = run_batch(&study, 0, 4, Some(2), &|| false).unwrap();
/// assert_eq!(one, two); // the thread count never changes a result
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub fn run_batch<T>(
    study: &Study<T>,
    start: u64,
    stop: u64,
    threads: Option<usize>,
    halt: &(dyn Fn() -> bool + Sync),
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
            .map(|i| study.run_until(i, halt))
            .collect()
    }))
}
