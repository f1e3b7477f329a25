//! The parallel map over the runs of a [`Study`]: rayon, a pool of the
//! requested size, results in run order. Each run depends only on `(seed, index)`, so the
//! output is identical for any thread count or split of the index range.

use rayon::prelude::*;

use crate::{self as batch, Batch, Engine, Isa, Lanes, Start};
use geosmc::closed_loop::{Recorder, RunResult};
use geosmc::error::ParamError;
use geosmc::monte_carlo::{Outcome, Study};

/// The workers' stack. The loops are whole functions of inlined equations: optimized, the
/// AVX-512 copies' frames are 119 kB, but an unoptimized build (a doctest, a debug build of
/// a user's crate) needs more than rayon's default 2 MiB for the AVX-512 × 8 recording loop.
/// 16 MiB is reserved, not committed: only the pages a frame touches are.
const WORKER_STACK: usize = 16 << 20;

/// Runs `study` for the indices `start..stop` on `threads` threads (`None`: all cores), in
/// batches of `engine`'s lanes. Once `halt()` says so, the runs in flight stop within 1024
/// steps ([`Failure::Stopped`](geosmc::closed_loop::Failure::Stopped)) and the batches not yet
/// begun are skipped (one check each): a halted call returns only the runs it began (each
/// names its `index`; a caller's Ctrl-C discards them).
///
/// # Errors
/// The thread pool could not be built.
///
/// # Examples
/// ```
/// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
/// use geosmc_batch::{parallel::run_batch, Engine, Isa};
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
    let mut builder = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK);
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
                let runs = if halt() {
                    first..first
                } else {
                    first..(first + width).min(stop)
                };
                engine.run(study, runs, halt)
            })
            .collect()
    }))
}

/// [`batch::simulate`](crate::simulate) on `threads` threads (`None`: all cores), one task per batch of lanes:
/// the same results, in run order, for any thread count. Where the thread pool cannot be
/// built, the runs go on the calling thread.
///
/// # Errors
/// As [`batch::simulate`](crate::simulate): one recorder per start, a noise generator exactly with noise.
///
/// # Examples
/// ```
/// use geosmc_batch::{simulate, Batch, Isa, Start};
/// use geosmc::monte_carlo::MetricsRecorder;
/// use geosmc_batch::parallel::simulate_batch;
/// use geosmc::{AnyController, Inertia, Options, Profile, Reference};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let c = AnyController::table1("gsmc", m).unwrap();
/// let options = Options::from_duration(1.0, 1e-2)?;
/// let reference = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let starts: Vec<Start<f64>> = (0..9)
///     .map(|i| Start { q0: Vector4::new(0.6, 0.0, 0.8, 0.0), omega0: Vector3::new(0.0, 0.01 * i as f64, 0.0), reference, noise: None })
///     .collect();
/// let batch = Batch { body: m, wheels: None, controller: &c, options: &options };
/// let mut a = vec![MetricsRecorder::default(); 9];
/// let mut b = a.clone();
/// let one = simulate(Isa::best(), &batch, &starts, &mut a)?;
/// let two = simulate_batch(Isa::best(), &batch, &starts, &mut b, Some(2))?;
/// assert_eq!((one, a), (two, b));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub fn simulate_batch<T, R>(
    isa: Isa,
    run: &Batch<'_, T>,
    starts: &[Start<T>],
    recorders: &mut [R],
    threads: Option<usize>,
) -> Result<Vec<RunResult<T>>, ParamError>
where
    T: Lanes + Send + Sync,
    R: Recorder<T> + Send,
{
    let mut builder = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK);
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    // A wrong recorder count is refused by `batch::simulate`, as it would be on a thread.
    let pool = match builder.build() {
        Ok(pool) if recorders.len() == starts.len() => pool,
        _ => return batch::simulate(isa, run, starts, recorders),
    };
    let width = if isa.available() {
        T::simulate_width(isa).max(1)
    } else {
        1
    };
    let blocks: Result<Vec<Vec<RunResult<T>>>, ParamError> = pool.install(|| {
        starts
            .par_chunks(width)
            .zip(recorders.par_chunks_mut(width))
            .map(|(s, r)| batch::simulate(isa, run, s, r))
            .collect()
    });
    Ok(blocks?.into_iter().flatten().collect())
}
