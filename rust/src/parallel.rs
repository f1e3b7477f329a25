//! The parallel map over the runs of a [`Study`] (feature `parallel`): rayon, a pool of the
//! requested size, results in run order. Each run depends only on `(seed, index)`, so the
//! output is identical for any thread count or split of the index range.

use rayon::prelude::*;

use crate::batch::{Engine, Lanes};
use crate::monte_carlo::{Outcome, Study};

/// Runs `study` for the indices `start..stop` on `threads` threads (`None`: all cores), in
/// batches of `engine`'s lanes; once `halt()` says so, the runs in flight stop within 1024 steps and the rest at their
/// first ([`Failure::Stopped`](crate::closed_loop::Failure::Stopped)).
///
/// # Errors
/// The thread pool could not be built.
///
/// # Examples
/// ```
/// use geosmc::{batch::{Engine, Isa}, monte_carlo::{Draw, Spread, Study}, parallel::run_batch, AnyController, Inertia, Options, Profile};
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let study = Study::new(m, AnyController::table1("gsmc", m).unwrap(),
///     Spread::new(Draw::Uniform, Draw::Uniform)?, Profile::constant(Vector3::zeros())?,
///     Options::new(1e-2, 10)?, 0);
/// let scalar = Engine::new::<f64>(1, Isa::Baseline)?;
/// let one = run_batch(&study, 0, 7, Some(1), scalar, &|| false).unwrap();
/// let two = run_batch(&study, 0, 7, Some(2), Engine::auto::<f64>(), &|| false).unwrap();
/// assert_eq!(one, two); // neither the thread count nor the lanes change a result
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub fn run_batch<T>(
    study: &Study<T>,
    start: u64,
    stop: u64,
    threads: Option<usize>,
    engine: Engine,
    halt: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Outcome<T>>, rayon::ThreadPoolBuildError>
where
    T: Lanes + Send + Sync,
{
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build()?;
    // One task per batch of lanes (per run on the scalar path).
    let width = engine.width() as u64;
    let batches = stop.saturating_sub(start).div_ceil(width);
    Ok(pool.install(|| {
        (0..batches)
            .into_par_iter()
            .flat_map_iter(|b| {
                let first = start + b * width;
                engine.run(study, first..(first + width).min(stop), halt)
            })
            .collect()
    }))
}
