//! The batch engine's entry point (feature `std`): runs of a Monte Carlo [`Study`] side by side
//! in SIMD lanes, with the lane width and the instruction set chosen at run time.
//!
//! The loop is the one generic [`Study::run_lanes`]; this module only instantiates it.
//! - **Widths**: `f64` in 2, 4 or 8 lanes (simba's `AutoSimd` arrays). Width 1 is the scalar
//!   [`Study::run_until`]. `f32` lanes exist in the core (`Study::<f32>::run_lanes` with
//!   `AutoF32x8` or `AutoF32x16`, tested bit for bit) but are not instantiated here yet: each
//!   width and instruction set is one more copy of the whole inlined loop per law, and they
//!   cost build time (the Python API has no `precision` argument yet).
//! - **Instruction sets** (x86-64): the build's baseline (SSE2 for a portable wheel), and the
//!   same code compiled for AVX2 + FMA (`#[target_feature]`), called only when
//!   `is_x86_feature_detected!` finds them. AVX-512 is not dispatched to: on the benchmark
//!   machine it was no faster than AVX2 (benches/README.md, "Batched lanes"), and every
//!   instruction set is another copy of the loop. The whole step is `#[inline(always)]`
//!   into those functions, so it really is compiled for them (`fixed.rs` says why that
//!   needed the small products written out). On other targets the baseline is all there is
//!   (NEON on aarch64).
//! - **No FMA contraction.** Enabling the `fma` feature lets LLVM use FMA instructions where
//!   the source asks for them (`mul_add`); Rust never fuses a separate multiply and add, so
//!   each lane stays equal to its scalar run bit for bit on every instruction set
//!   (`tests/batch_loop.rs` checks the baseline lanes of every law, `tests/test_batch.py` the
//!   AVX2 path from Python). A contracted variant is not offered.

#![allow(unsafe_code)]

use nalgebra::{RealField, SimdRealField};
use simba::simd::{AutoF64x2, AutoF64x4, AutoF64x8};

use crate::error::{ParamError, Rule};
use crate::lanes::MAX_LANES;
use crate::monte_carlo::{Outcome, Study};

/// The instruction sets the engine can run on.
///
/// # Examples
/// ```
/// use geosmc::batch::Isa;
/// assert!(Isa::Baseline.available());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// What the build targets (SSE2 on a portable x86-64 wheel, NEON on aarch64).
    Baseline,
    /// AVX2 with FMA (x86-64, when the CPU has them).
    Avx2,
}

impl Isa {
    /// The names, in the API's spelling.
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::Isa;
    /// assert_eq!(Isa::NAMES, [Isa::Baseline.name(), Isa::Avx2.name()]);
    /// ```
    pub const NAMES: &'static [&'static str] = &["baseline", "avx2"];

    /// The name.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::batch::Isa::Avx2.name(), "avx2");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Avx2 => "avx2",
        }
    }

    /// Whether this CPU can run it.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::batch::Isa::Baseline.available());
    /// ```
    #[must_use]
    pub fn available(self) -> bool {
        match self {
            Self::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The instruction set the engine uses by default: AVX2 + FMA if the CPU has them, else
    /// the baseline.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::batch::Isa::best().available());
    /// ```
    #[must_use]
    pub fn best() -> Self {
        if Self::Avx2.available() {
            Self::Avx2
        } else {
            Self::Baseline
        }
    }
}

/// A scalar the engine batches (`f64`), with its lane widths.
///
/// # Examples
/// ```
/// use geosmc::batch::Lanes;
/// assert_eq!(f64::WIDTHS, [2, 4, 8]);
/// ```
pub trait Lanes: RealField + Copy {
    /// The widths it runs, besides 1.
    const WIDTHS: &'static [usize];
    /// The default width on `isa` (the fastest measured, benches/README.md).
    fn auto_width(isa: Isa) -> usize;

    /// The runs `indices` (exactly `width` of them) in `width` lanes on `isa`; `false` if the
    /// width is not one of [`WIDTHS`](Self::WIDTHS), the CPU lacks `isa`, or
    /// [`Study::run_lanes`] refuses.
    fn run_lanes(
        study: &Study<Self>,
        width: usize,
        isa: Isa,
        indices: &[u64],
        halt: &(dyn Fn() -> bool + Sync),
        out: &mut [Outcome<Self>],
    ) -> bool;
}

/// `Study::run_lanes::<W>` compiled for `$features`, to be called only where the CPU has them.
macro_rules! compiled_for {
    ($name:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $name<W: SimdRealField<Element = T> + Copy, T: RealField + Copy>(
            study: &Study<T>,
            indices: &[u64],
            halt: &(dyn Fn() -> bool + Sync),
            out: &mut [Outcome<T>],
        ) -> bool {
            study.run_lanes::<W>(indices, halt, out)
        }
    };
}
compiled_for!(run_avx2, "avx2,fma");

fn run_on<W: SimdRealField<Element = T> + Copy, T: RealField + Copy>(
    study: &Study<T>,
    isa: Isa,
    indices: &[u64],
    halt: &(dyn Fn() -> bool + Sync),
    out: &mut [Outcome<T>],
) -> bool {
    if !isa.available() {
        return false;
    }
    match isa {
        Isa::Baseline => study.run_lanes::<W>(indices, halt, out),
        // SAFETY: `available()` has just found the features these functions are compiled for.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { run_avx2::<W, T>(study, indices, halt, out) },
        #[cfg(not(target_arch = "x86_64"))]
        _ => false,
    }
}

impl Lanes for f64 {
    const WIDTHS: &'static [usize] = &[2, 4, 8];
    /// 4 lanes on AVX2 (one ymm register per value), 2 on the baseline: on the benchmark
    /// machine the wider batches were slower, their values spill to the stack.
    fn auto_width(isa: Isa) -> usize {
        match isa {
            Isa::Avx2 => 4,
            Isa::Baseline => 2,
        }
    }

    fn run_lanes(
        study: &Study<f64>,
        width: usize,
        isa: Isa,
        indices: &[u64],
        halt: &(dyn Fn() -> bool + Sync),
        out: &mut [Outcome<f64>],
    ) -> bool {
        match width {
            2 => run_on::<AutoF64x2, f64>(study, isa, indices, halt, out),
            4 => run_on::<AutoF64x4, f64>(study, isa, indices, halt, out),
            8 => run_on::<AutoF64x8, f64>(study, isa, indices, halt, out),
            _ => false,
        }
    }
}

/// How a batch runs: `width` lanes (1: the scalar path) on `isa`.
///
/// # Examples
/// ```
/// use geosmc::batch::{Engine, Isa};
/// let e = Engine::new::<f64>(2, Isa::Baseline)?;
/// assert_eq!((e.width(), e.isa()), (2, Isa::Baseline));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Engine {
    width: usize,
    isa: Isa,
}

impl Engine {
    /// `width` lanes of `T` on `isa`.
    ///
    /// # Errors
    /// `lanes` must be 1 or one of `T`'s widths (`f64`: 2, 4, 8); `isa` must be available on
    /// this CPU.
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::{Engine, Isa};
    /// assert!(Engine::new::<f64>(4, Isa::Baseline).is_ok());
    /// assert_eq!(Engine::new::<f64>(16, Isa::Baseline).unwrap_err().param, "lanes");
    /// ```
    pub fn new<T: Lanes>(width: usize, isa: Isa) -> Result<Self, ParamError> {
        if width != 1 && !T::WIDTHS.contains(&width) {
            let names: &'static [&'static str] = &["auto", "1", "2", "4", "8"];
            return Err(ParamError::new("lanes", Rule::NotOneOf(names)).got(width as f64));
        }
        if !isa.available() {
            return Err(ParamError::new("isa", Rule::NotOneOf(Isa::NAMES)));
        }
        Ok(Self { width, isa })
    }

    /// The default: [`Isa::best`] and its [`auto_width`](Lanes::auto_width).
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::{Engine, Lanes};
    /// let e = Engine::auto::<f64>();
    /// assert_eq!(e.width(), f64::auto_width(e.isa()));
    /// ```
    #[must_use]
    pub fn auto<T: Lanes>() -> Self {
        Self::auto_on::<T>(Isa::best())
    }

    /// The default width on `isa`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::{Engine, Isa};
    /// assert_eq!(Engine::auto_on::<f64>(Isa::Baseline).width(), 2);
    /// ```
    #[must_use]
    pub fn auto_on<T: Lanes>(isa: Isa) -> Self {
        Self {
            width: T::auto_width(isa),
            isa,
        }
    }

    /// The same width on `isa` (which must be [available](Isa::available); an unavailable
    /// one runs the scalar path).
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::{Engine, Isa};
    /// assert_eq!(Engine::auto::<f64>().with_isa(Isa::Baseline).isa(), Isa::Baseline);
    /// ```
    #[must_use]
    pub fn with_isa(self, isa: Isa) -> Self {
        Self { isa, ..self }
    }

    /// The lane width (1: scalar).
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::{Engine, Isa};
    /// assert_eq!(Engine::new::<f64>(1, Isa::Baseline)?.width(), 1);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn width(&self) -> usize {
        self.width
    }

    /// The instruction set.
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::{Engine, Isa};
    /// assert!(Engine::auto::<f64>().isa().available());
    /// ```
    #[must_use]
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// The runs `runs` of `study`, in order: whole batches of `width` lanes, and a last,
    /// partial batch padded with copies of its last run (the copies are dropped). Each
    /// outcome equals [`Study::run_until`]'s, to the bit.
    ///
    /// # Examples
    /// ```
    /// use geosmc::batch::Engine;
    /// use geosmc::monte_carlo::{Draw, Spread, Study};
    /// use geosmc::{AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let study = Study::new(m, AnyController::table1("gsmc", m).unwrap(),
    ///     Spread::new(Draw::Uniform, Draw::Uniform)?, Profile::constant(Vector3::zeros())?,
    ///     Options::from_duration(1.0, 1e-2)?, 3);
    /// let out = Engine::auto::<f64>().run(&study, 10..15, &|| false);
    /// assert!(out.iter().zip(10..).all(|(o, i)| *o == study.run(i)));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn run<T: Lanes>(
        &self,
        study: &Study<T>,
        runs: core::ops::Range<u64>,
        halt: &(dyn Fn() -> bool + Sync),
    ) -> Vec<Outcome<T>> {
        let w = self.width as u64;
        let mut out =
            Vec::with_capacity(usize::try_from(runs.end.saturating_sub(runs.start)).unwrap_or(0));
        let mut start = runs.start;
        while start < runs.end {
            let count = (runs.end - start).min(w);
            let indices: [u64; MAX_LANES] =
                core::array::from_fn(|i| start + (i as u64).min(count - 1));
            let mut batch: [Outcome<T>; MAX_LANES] =
                core::array::from_fn(|i| study.pending(indices[i]));
            let lanes = &indices[..self.width];
            let batched = w > 1
                && T::run_lanes(
                    study,
                    self.width,
                    self.isa,
                    lanes,
                    halt,
                    &mut batch[..self.width],
                );
            if !batched {
                for (o, &i) in batch.iter_mut().zip(&indices[..count as usize]) {
                    *o = study.run_until(i, halt);
                }
            }
            out.extend_from_slice(&batch[..count as usize]);
            start += count;
        }
        out
    }
}
