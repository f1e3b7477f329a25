//! # geosmc-batch — the batch engine
//!
//! Runs of a Monte Carlo [`Study`] (and closed loops from given starts, [`simulate`]) side by
//! side in SIMD lanes, with the lane width and the instruction set chosen at run time, and
//! the parallel map over them ([`parallel`], rayon). The equations are the core's (`geosmc`),
//! written once over `SimdRealField`; this crate compiles them for the lanes.
//!
//! The loop is the core's one generic closed loop (`closed_loop::run_lanes`, driven by
//! `Study::run_lanes`); this crate only instantiates it, **once per (width, instruction set,
//! precision)**. The law is not a parameter of the copy: the controller is the registry's
//! [`AnyLanes`] enum, and the law is chosen inside the loop by one predictable `match` per
//! call, as the scalar loop does with [`AnyController`]. A new law adds an arm to each copy,
//! not a copy.
//! - **Widths**: only those `lanes="auto"` picks, the fastest measured on each instruction set
//!   (benches/README.md, "Build and CI times" and "Batched lanes"): `f64` × 2 on the baseline
//!   and × 4 on AVX2, `f32` × 4 on the baseline and × 8 on AVX2; simba's `AutoSimd` arrays.
//!   Width 1 is the scalar [`Study::run_until`]. An `f32` study is an `f64` one rounded
//!   ([`Cast`](geosmc::precision::Cast)); [`simulate`] batches `f64` only (`f32` starts run
//!   one at a time).
//! - **Instruction sets** (x86-64): the build's baseline (SSE2 for a portable wheel), and the
//!   same code compiled for AVX2 + FMA (`#[target_feature]`), called only when
//!   `is_x86_feature_detected!` finds them. AVX-512 is not dispatched to: on the benchmark
//!   machine it was no faster than AVX2 (benches/README.md, "Batched lanes"), and every
//!   instruction set is another copy of the loop. The whole step is `#[inline(always)]`
//!   into those functions, so it really is compiled for them (`fixed.rs` says why that
//!   needed the small products written out). On other targets the baseline is all there is
//!   (NEON on aarch64, checked bit for bit under qemu-user by `scripts/aarch64.sh`).
//! - **No FMA contraction.** Enabling the `fma` feature lets LLVM use FMA instructions where
//!   the source asks for them (`mul_add`); Rust never fuses a separate multiply and add, so
//!   each lane stays equal to its scalar run bit for bit on every instruction set
//!   (`tests/rust/batch_loop.rs` checks every width and instruction set this CPU has, for
//!   every law; `tests/test_batch.py` the same from Python). A contracted variant is not
//!   offered.

// The functions compiled for AVX2 are called only after the CPU was found to have it.
#![allow(unsafe_code)]
#![warn(missing_docs)]
#![warn(clippy::missing_errors_doc)]

pub mod parallel;

use nalgebra::{RealField, SimdRealField, Vector3, Vector4};
use simba::simd::{AutoF32x4, AutoF32x8, AutoF64x2, AutoF64x4, AutoF64x8};

use geosmc::actuators::drive::WheelDrive;
use geosmc::actuators::wheels::MAX_WHEELS;
use geosmc::any_vehicle::{AnyVehicle, Outlined, VehicleLanes, WheelCalls};
use geosmc::closed_loop::{Lanes as PerLane, Options, Recorder, RunResult, run_lanes};
use geosmc::controllers::{AnyController, AnyLanes};
use geosmc::error::{ParamError, Rule};
use geosmc::inertia::Inertia;
use geosmc::lanes::{MAX_LANES, gather_matrix};
use geosmc::monte_carlo::{Outcome, Study};
use geosmc::noise::Noise;
use geosmc::plant::RigidBody;
use geosmc::reference::Reference;

/// The instruction sets the engine can run on.
///
/// # Examples
/// ```
/// use geosmc_batch::Isa;
/// assert!(Isa::Baseline.available());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// What the build targets (SSE2 on a portable x86-64 wheel, NEON on aarch64).
    Baseline,
    /// AVX2 with FMA (x86-64, when the CPU has them).
    Avx2,
    /// AVX-512 (F, DQ, VL) with AVX2 and FMA (x86-64, when the CPU has them): `f64` × 8.
    /// `f32` runs its AVX2 copy there, which was faster than AVX-512's (benches/README.md,
    /// "The ideal loop by stage").
    Avx512,
}

impl Isa {
    /// The names, in the API's spelling.
    ///
    /// # Examples
    /// ```
    /// use geosmc_batch::Isa;
    /// assert_eq!(Isa::NAMES, Isa::ALL.map(Isa::name));
    /// ```
    pub const NAMES: &'static [&'static str] = &["baseline", "avx2", "avx512"];

    /// Every instruction set, in the order of [`NAMES`](Self::NAMES).
    ///
    /// # Examples
    /// ```
    /// use geosmc_batch::Isa;
    /// assert!(Isa::ALL.iter().any(|i| i.available()));
    /// ```
    pub const ALL: [Self; 3] = [Self::Baseline, Self::Avx2, Self::Avx512];

    /// The instruction set of a name in [`NAMES`](Self::NAMES).
    ///
    /// # Examples
    /// ```
    /// use geosmc_batch::Isa;
    /// assert_eq!(Isa::from_name("avx512"), Some(Isa::Avx512));
    /// assert_eq!(Isa::from_name("sse9"), None);
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.name() == name)
    }

    /// The name.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc_batch::Isa::Avx2.name(), "avx2");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Avx2 => "avx2",
            Self::Avx512 => "avx512",
        }
    }

    /// Whether this CPU can run it.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc_batch::Isa::Baseline.available());
    /// ```
    #[must_use]
    pub fn available(self) -> bool {
        match self {
            Self::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => {
                Self::Avx2.available()
                    && is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx512dq")
                    && is_x86_feature_detected!("avx512vl")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The instruction set the engine uses by default: the widest the CPU has (AVX-512, then
    /// AVX2 + FMA, then the baseline).
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc_batch::Isa::best().available());
    /// ```
    #[must_use]
    pub fn best() -> Self {
        [Self::Avx512, Self::Avx2]
            .into_iter()
            .find(|i| i.available())
            .unwrap_or(Self::Baseline)
    }
}

/// A scalar the engine batches (`f64`, `f32`), with its lane widths on each instruction set.
///
/// # Examples
/// ```
/// use geosmc_batch::{Isa, Lanes};
/// assert_eq!(f64::widths(Isa::Baseline), [2]);
/// assert_eq!(f32::widths(Isa::Avx2), [8]);
/// ```
pub trait Lanes: RealField + Copy {
    /// The widths it runs on `isa`, besides 1.
    fn widths(isa: Isa) -> &'static [usize];
    /// The `lanes` values it accepts on `isa`, for error messages (`"auto"`, `"1"` and the
    /// widths).
    fn lane_names(isa: Isa) -> &'static [&'static str];
    /// The default width on `isa` (the fastest measured, benches/README.md).
    fn auto_width(isa: Isa) -> usize;

    /// The runs `indices` (exactly `width` of them) in `width` lanes on `isa`; `false` if the
    /// width is not one of [`widths`](Self::widths)`(isa)`, the CPU lacks `isa`, or
    /// [`Study::run_lanes`] refuses.
    fn run_lanes(
        study: &Study<Self>,
        width: usize,
        isa: Isa,
        indices: &[u64],
        halt: &(dyn Fn() -> bool + Sync),
        out: &mut [Outcome<Self>],
    ) -> bool;

    /// The closed loops of `starts` (at most [`simulate_width`](Self::simulate_width)`(isa)`
    /// of them) side by side on `isa`, into `recorders` and `results` (one each per start);
    /// `false`, with nothing run, if the lanes cannot be formed or the CPU lacks `isa`.
    fn simulate_lanes<R: Recorder<Self>>(
        isa: Isa,
        run: &Batch<'_, Self>,
        starts: &[Start<Self>],
        recorders: &mut [R],
        results: &mut [RunResult<Self>],
    ) -> bool;

    /// The width [`simulate`] runs at on `isa` (its default, [`auto_width`](Self::auto_width)).
    fn simulate_width(isa: Isa) -> usize {
        Self::auto_width(isa)
    }
}

/// `Study::run_lanes::<W>` in a function of its own (one copy of the loop per width, and the
/// copies compile in parallel codegen units), compiled for the build's baseline or, with
/// `$features`, for those features (to be called only where the CPU has them); `$stage` is
/// how it calls the wheel stage ([`WheelCalls`]), compiled for the same.
macro_rules! compiled_for {
    ($name:ident, $stage:ident $(, $features:literal)?) => {
        $(
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = $features)]
        )?
        #[inline(never)]
        fn $name<W: SimdRealField<Element = T> + Copy, T: RealField + Copy>(
            study: &Study<T>,
            indices: &[u64],
            halt: &(dyn Fn() -> bool + Sync),
            out: &mut [Outcome<T>],
        ) -> bool {
            study.run_lanes_on::<W, $stage>($stage, indices, halt, out)
        }
    };
}
compiled_for!(run_baseline, Outlined);
compiled_for!(run_avx2, Avx2Wheels, "avx2,fma");
compiled_for!(
    run_avx512,
    Avx512Wheels,
    "avx2,fma,avx512f,avx512dq,avx512vl"
);

/// A wheel stage compiled for `$features`, one function per call (as [`Outlined`] is for the
/// baseline): `$Stage` (a unit struct) is what the loops compiled for the same features pass
/// as their [`WheelCalls`], `$module` holds its functions. Only those loops make one.
macro_rules! wheel_stage {
    ($Stage:ident, $module:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[derive(Clone, Copy)]
        struct $Stage;

        #[cfg(target_arch = "x86_64")]
        mod $module {
            use geosmc::actuators::drive::WheelDrive;
            use geosmc::actuators::wheels::MAX_WHEELS;
            use geosmc::vehicle::Vehicle;
            use nalgebra::{RealField, SimdRealField, Vector3, Vector4};

            /// [`Vehicle::momentum`] of `d` (the wheels' momentum).
            #[target_feature(enable = $features)]
            #[inline(never)]
            pub(super) fn momentum<W: SimdRealField + Copy>(
                d: &WheelDrive<W>,
                omega: &Vector3<W>,
                speeds: &[W; MAX_WHEELS],
            ) -> Option<Vector3<W>>
            where
                W::Element: RealField + Copy,
            {
                d.momentum(omega, speeds)
            }

            /// [`Vehicle::actuate`] of `d` (the allocation with its limits).
            #[target_feature(enable = $features)]
            #[inline(never)]
            pub(super) fn actuate<W: SimdRealField + Copy>(
                d: &WheelDrive<W>,
                tau_c: &Vector3<W>,
                omega: &Vector3<W>,
                speeds: &[W; MAX_WHEELS],
                step: usize,
            ) -> (Vector3<W>, [W; MAX_WHEELS])
            where
                W::Element: RealField + Copy,
            {
                d.actuate(tau_c, omega, speeds, step)
            }

            /// [`Vehicle::advance`] of `d` (the step of body and wheels).
            #[target_feature(enable = $features)]
            #[inline(never)]
            #[allow(clippy::too_many_arguments)]
            pub(super) fn advance<W: SimdRealField + Copy>(
                d: &WheelDrive<W>,
                q: &Vector4<W>,
                omega: &Vector3<W>,
                speeds: &[W; MAX_WHEELS],
                tau: &Vector3<W>,
                u: &[W; MAX_WHEELS],
                disturbance: &Vector3<W>,
                dt: W,
                step: usize,
            ) -> (Vector4<W>, Vector3<W>, [W; MAX_WHEELS])
            where
                W::Element: RealField + Copy,
            {
                d.advance(q, omega, speeds, tau, u, disturbance, dt, step)
            }
        }

        // SAFETY (every call below): a `$Stage` exists only inside the loops compiled for
        // `$features`, which are called only where the CPU was found to have them.
        #[cfg(target_arch = "x86_64")]
        impl<W: SimdRealField + Copy> WheelCalls<W> for $Stage
        where
            W::Element: RealField + Copy,
        {
            #[inline(always)]
            fn momentum(
                d: &WheelDrive<W>,
                omega: &Vector3<W>,
                speeds: &[W; MAX_WHEELS],
            ) -> Option<Vector3<W>> {
                unsafe { $module::momentum(d, omega, speeds) }
            }

            #[inline(always)]
            fn actuate(
                d: &WheelDrive<W>,
                tau_c: &Vector3<W>,
                omega: &Vector3<W>,
                speeds: &[W; MAX_WHEELS],
                step: usize,
            ) -> (Vector3<W>, [W; MAX_WHEELS]) {
                unsafe { $module::actuate(d, tau_c, omega, speeds, step) }
            }

            #[inline(always)]
            fn advance(
                d: &WheelDrive<W>,
                q: &Vector4<W>,
                omega: &Vector3<W>,
                speeds: &[W; MAX_WHEELS],
                tau: &Vector3<W>,
                u: &[W; MAX_WHEELS],
                disturbance: &Vector3<W>,
                dt: W,
                step: usize,
            ) -> (Vector4<W>, Vector3<W>, [W; MAX_WHEELS]) {
                unsafe { $module::advance(d, q, omega, speeds, tau, u, disturbance, dt, step) }
            }
        }
    };
}
// The AVX-512 loop has its own stage: only its f64 × 8 instantiates it, so it replaces AVX2's
// stage at × 8 rather than adding one (44 against 47–53 ns per wheel lane-step,
// benches/README.md).
wheel_stage!(Avx2Wheels, avx2_wheels, "avx2,fma");
wheel_stage!(
    Avx512Wheels,
    avx512_wheels,
    "avx2,fma,avx512f,avx512dq,avx512vl"
);

/// The widths built for a precision, per instruction set, and the dispatch to them: the one
/// table that says which copies of the loop exist (each row is one copy, benches/README.md
/// says why each is kept).
macro_rules! lane_table {
    ($T:ty, baseline: [$($bw:literal => $BW:ty),*], avx2: [$($aw:literal => $AW:ty),*],
     avx512: $run512:ident [$($xw:literal => $XW:ty),*]) => {
        fn widths(isa: Isa) -> &'static [usize] {
            match isa {
                Isa::Baseline => &[$($bw),*],
                Isa::Avx2 => &[$($aw),*],
                Isa::Avx512 => &[$($xw),*],
            }
        }

        fn lane_names(isa: Isa) -> &'static [&'static str] {
            match isa {
                Isa::Baseline => &["auto", "1", $(stringify!($bw)),*],
                Isa::Avx2 => &["auto", "1", $(stringify!($aw)),*],
                Isa::Avx512 => &["auto", "1", $(stringify!($xw)),*],
            }
        }

        fn run_lanes(
            study: &Study<$T>,
            width: usize,
            isa: Isa,
            indices: &[u64],
            halt: &(dyn Fn() -> bool + Sync),
            out: &mut [Outcome<$T>],
        ) -> bool {
            if !isa.available() {
                return false;
            }
            match (isa, width) {
                $( (Isa::Baseline, $bw) => run_baseline::<$BW, $T>(study, indices, halt, out), )*
                $(
                    // SAFETY: `available()` has just found the features it is compiled for.
                    #[cfg(target_arch = "x86_64")]
                    (Isa::Avx2, $aw) => unsafe { run_avx2::<$AW, $T>(study, indices, halt, out) },
                )*
                $(
                    // SAFETY: as above.
                    #[cfg(target_arch = "x86_64")]
                    (Isa::Avx512, $xw) => unsafe { $run512::<$XW, $T>(study, indices, halt, out) },
                )*
                _ => false,
            }
        }
    };
}

/// The closed loops of `starts` in the lanes of `W`, padded with copies of the last start
/// (their samples and outcomes are dropped). One call of the loop, with or without noise, and
/// the law chosen inside it ([`AnyLanes`]).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn simulate_in<
    W: SimdRealField<Element = T> + Copy,
    T: RealField + Copy,
    R: Recorder<T>,
    S: WheelCalls<W>,
>(
    stage: S,
    run: &Batch<'_, T>,
    starts: &[Start<T>],
    recorders: &mut [R],
    results: &mut [RunResult<T>],
) -> bool {
    let (n, count) = (W::LANES, starts.len());
    let Some(last) = starts.last() else {
        return false;
    };
    if n > MAX_LANES || count > n || recorders.len() != count || results.len() != count {
        return false;
    }
    let pick = |lane: usize| starts.get(lane).unwrap_or(last);
    let mut references: [Reference<T>; MAX_LANES] =
        core::array::from_fn(|lane| pick(lane).reference);
    let mut noise: [Option<Noise>; MAX_LANES] =
        core::array::from_fn(|lane| pick(lane).noise.clone());
    let noisy = run.options.noise_source(0).is_some();
    if noise[..n].iter().any(|g| g.is_some() != noisy) {
        return false;
    }
    let mut generators: Option<[Noise; MAX_LANES]> = noise[0]
        .clone()
        .map(|n0| core::array::from_fn(|lane| noise[lane].take().unwrap_or_else(|| n0.clone())));
    let noise: &mut [Noise] = match generators.as_mut() {
        Some(g) => &mut g[..n],
        None => &mut [],
    };
    let vehicle = match run.wheels {
        Some(d) => {
            let drives = [*d; MAX_LANES];
            let Ok(drive) = WheelDrive::<W>::gather(&drives[..n]) else {
                return false;
            };
            VehicleLanes::Wheels(drive, stage)
        }
        None => {
            let bodies = [run.body; MAX_LANES];
            let Some(body) = Inertia::<W>::from_lanes(&bodies[..n]) else {
                return false;
            };
            VehicleLanes::Rigid(RigidBody::new(body))
        }
    };
    let laws = [*run.controller; MAX_LANES];
    let Some(mut controller) = AnyLanes::<W>::from_lanes(&laws[..n]) else {
        return false;
    };
    let mut lane_results: [RunResult<T>; MAX_LANES] = [Ok((last.q0, last.omega0)); MAX_LANES];
    let lanes = PerLane {
        references: &mut references[..n],
        noise,
        recorders,
        results: &mut lane_results[..n],
    };
    let q0: Vector4<W> = gather_matrix(|lane| pick(lane).q0);
    let omega0: Vector3<W> = gather_matrix(|lane| pick(lane).omega0);
    if run_lanes(&vehicle, &mut controller, &q0, &omega0, run.options, lanes).is_err() {
        return false;
    }
    results.copy_from_slice(&lane_results[..count]);
    true
}

/// [`simulate_in`] compiled for AVX2 + FMA, to be called only where the CPU has them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn simulate_avx2<W: SimdRealField<Element = T> + Copy, T: RealField + Copy, R: Recorder<T>>(
    run: &Batch<'_, T>,
    starts: &[Start<T>],
    recorders: &mut [R],
    results: &mut [RunResult<T>],
) -> bool {
    simulate_in::<W, T, R, Avx2Wheels>(Avx2Wheels, run, starts, recorders, results)
}

/// [`simulate_in`] compiled for AVX-512, to be called only where the CPU has it: one more copy
/// of the recording loop (+0.13 MB, +6 s of a release build), which took 1000 Table 1 runs
/// from 1.69 to 1.28–1.30 s (benches/README.md).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512dq,avx512vl")]
fn simulate_avx512<W: SimdRealField<Element = T> + Copy, T: RealField + Copy, R: Recorder<T>>(
    run: &Batch<'_, T>,
    starts: &[Start<T>],
    recorders: &mut [R],
    results: &mut [RunResult<T>],
) -> bool {
    simulate_in::<W, T, R, Avx512Wheels>(Avx512Wheels, run, starts, recorders, results)
}

impl Lanes for f64 {
    lane_table!(f64, baseline: [2 => AutoF64x2], avx2: [4 => AutoF64x4],
        avx512: run_avx512 [8 => AutoF64x8]);

    /// 8 lanes on AVX-512 and 4 on AVX2 (one zmm or ymm register per value), 2 on the
    /// baseline (one xmm): the wider batches were slower on AVX2 and the baseline
    /// (benches/README.md), their values spill to the stack, so they are not built.
    fn auto_width(isa: Isa) -> usize {
        match isa {
            Isa::Avx512 => 8,
            Isa::Avx2 => 4,
            Isa::Baseline => 2,
        }
    }

    /// The default widths (2 on the baseline, 4 on AVX2): one copy of the loop each, per
    /// recorder type.
    fn simulate_lanes<R: Recorder<f64>>(
        isa: Isa,
        run: &Batch<'_, f64>,
        starts: &[Start<f64>],
        recorders: &mut [R],
        results: &mut [RunResult<f64>],
    ) -> bool {
        if !isa.available() {
            return false;
        }
        match isa {
            Isa::Baseline => simulate_in::<AutoF64x2, f64, R, Outlined>(
                Outlined, run, starts, recorders, results,
            ),
            // SAFETY (both): `available()` has just found the features it is compiled for.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe {
                simulate_avx2::<AutoF64x4, f64, R>(run, starts, recorders, results)
            },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe {
                simulate_avx512::<AutoF64x8, f64, R>(run, starts, recorders, results)
            },
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// 8 on AVX-512, 4 on AVX2, 2 on the baseline.
    fn simulate_width(isa: Isa) -> usize {
        match isa {
            Isa::Avx512 => 8,
            Isa::Avx2 => 4,
            Isa::Baseline => 2,
        }
    }
}

/// `f32` in one register per value: 4 lanes on the baseline (xmm), 8 on AVX2 (ymm). × 16 on
/// AVX2 tied × 8 and × 8 and × 16 on the baseline were slower (benches/README.md), so they
/// are not built.
impl Lanes for f32 {
    // On AVX-512, `f32` runs the AVX2 × 8 copy: AVX-512's × 16 and × 8 were slower
    // (benches/README.md, "The ideal loop by stage").
    lane_table!(f32, baseline: [4 => AutoF32x4], avx2: [8 => AutoF32x8],
        avx512: run_avx2 [8 => AutoF32x8]);

    /// 8 lanes on AVX2 and AVX-512 (one ymm register per value), 4 on the baseline (one
    /// xmm).
    fn auto_width(isa: Isa) -> usize {
        match isa {
            Isa::Avx2 | Isa::Avx512 => 8,
            Isa::Baseline => 4,
        }
    }

    /// Not batched: `simulate` runs `f32` starts one at a time (the Python API's
    /// `simulate_batch` is `f64`; each batched width would be one more copy of the loop).
    fn simulate_lanes<R: Recorder<f32>>(
        _isa: Isa,
        _run: &Batch<'_, f32>,
        _starts: &[Start<f32>],
        _recorders: &mut [R],
        _results: &mut [RunResult<f32>],
    ) -> bool {
        false
    }

    fn simulate_width(_isa: Isa) -> usize {
        1
    }
}

/// What every run of a [`simulate`] batch shares: the rigid body's inertia, the controller
/// (each run gets a fresh copy of it) and the options.
///
/// # Examples
/// ```
/// use geosmc_batch::Batch;
/// use geosmc::{AnyController, Inertia, Options};
/// let m = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
/// let c = AnyController::table1("gsmc", m).unwrap();
/// let batch = Batch { body: m, wheels: None, controller: &c, options: &Options::new(1e-2, 10)? };
/// assert_eq!(batch.controller.name(), "gsmc");
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Batch<'a, T: RealField + Copy> {
    /// The body's inertia `M`.
    pub body: Inertia<T>,
    /// The body's reaction wheels (their body's inertia is `body`), or `None`: ideal torque.
    pub wheels: Option<&'a WheelDrive<T>>,
    /// The controller.
    pub controller: &'a AnyController<T>,
    /// The step, the duration, the recording, the noise level, the limit and the disturbance.
    pub options: &'a Options<T>,
}

/// One run of a [`simulate`] batch: where the body starts, its reference, and its noise
/// generator (exactly when the options have noise; `closed_loop::run` draws from
/// `options.noise_source(stream)`).
///
/// # Examples
/// ```
/// use geosmc_batch::Start;
/// use geosmc::{Profile, Reference};
/// use nalgebra::{Vector3, Vector4};
/// let reference = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let start = Start { q0: Vector4::new(0.0, 1.0, 0.0, 0.0), omega0: Vector3::zeros(), reference, noise: None };
/// assert_eq!(start.q0[1], 1.0);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Start<T: RealField + Copy> {
    /// The initial attitude (used as given, as by `closed_loop::run`).
    pub q0: Vector4<T>,
    /// The initial body rate (rad/s).
    pub omega0: Vector3<T>,
    /// The reference (it is started at `t = 0`).
    pub reference: Reference<T>,
    /// The run's noise generator.
    pub noise: Option<Noise>,
}

/// The closed loops of `starts` on the rigid body of `run` (or on its wheels), side by side in the lanes of
/// `isa` ([`Lanes::simulate_width`]; the scalar loop where `isa` is not available): run `i`
/// is recorded by `recorders[i]` and equals the scalar `closed_loop::run` of its start, to
/// the bit. A run that fails gets its error and the others go on.
///
/// # Errors
/// One recorder per start, and a noise generator in each start exactly when `run.options`
/// has noise.
///
/// # Examples
/// ```
/// use geosmc_batch::{simulate, Batch, Isa, Start};
/// use geosmc::closed_loop::run;
/// use geosmc::monte_carlo::MetricsRecorder;
/// use geosmc::{AnyController, Inertia, Options, Profile, Reference, RigidBody};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let c = AnyController::table1("gsmc", m).unwrap();
/// let options = Options::from_duration(1.0, 1e-2)?;
/// let reference = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let starts: Vec<Start<f64>> = (0..3)
///     .map(|i| Start { q0: Vector4::new(0.6, 0.8, 0.0, 0.0), omega0: Vector3::new(0.1 * i as f64, 0.0, 0.0), reference, noise: None })
///     .collect();
/// let mut recorders = vec![MetricsRecorder::default(); 3];
/// let batch = Batch { body: m, wheels: None, controller: &c, options: &options };
/// let out = simulate(Isa::Baseline, &batch, &starts, &mut recorders)?;
/// let mut one = MetricsRecorder::default();
/// let alone = run(&RigidBody::new(m), &mut c.clone(), &reference, &starts[2].q0, &starts[2].omega0, &options, &mut one);
/// assert_eq!((out[2], recorders[2].metrics()), (alone, one.metrics()));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub fn simulate<T: Lanes, R: Recorder<T>>(
    isa: Isa,
    run: &Batch<'_, T>,
    starts: &[Start<T>],
    recorders: &mut [R],
) -> Result<Vec<RunResult<T>>, ParamError> {
    let runs = starts.len();
    if recorders.len() != runs {
        return Err(ParamError::new(
            "recorders",
            Rule::NotOnePerLane { lanes: runs },
        ));
    }
    let noisy = run.options.noise_source(0).is_some();
    if starts.iter().any(|s| s.noise.is_some() != noisy) {
        return Err(ParamError::new(
            "noise",
            Rule::NotOnePerLane { lanes: runs },
        ));
    }
    let width = if isa.available() {
        T::simulate_width(isa).clamp(1, MAX_LANES)
    } else {
        1
    };
    let plant = match run.wheels {
        Some(d) => AnyVehicle::Wheels(*d),
        None => AnyVehicle::Rigid(RigidBody::new(run.body)),
    };
    let mut out = Vec::with_capacity(runs);
    for (batch, recs) in starts.chunks(width).zip(recorders.chunks_mut(width)) {
        let first = Ok((batch[0].q0, batch[0].omega0));
        let mut results = [first; MAX_LANES];
        let results = &mut results[..batch.len()];
        if width == 1 || !T::simulate_lanes(isa, run, batch, recs, results) {
            for ((start, rec), result) in batch.iter().zip(recs.iter_mut()).zip(results.iter_mut())
            {
                let mut references = [start.reference];
                let mut noise = start.noise.clone();
                let lanes = PerLane {
                    references: &mut references,
                    noise: noise.as_mut().map_or(&mut [][..], core::slice::from_mut),
                    recorders: core::slice::from_mut(rec),
                    results: core::slice::from_mut(result),
                };
                let mut controller = *run.controller;
                run_lanes(
                    &plant,
                    &mut controller,
                    &start.q0,
                    &start.omega0,
                    run.options,
                    lanes,
                )?;
            }
        }
        out.extend_from_slice(results);
    }
    Ok(out)
}

/// How a batch runs: `width` lanes (1: the scalar path) on `isa`.
///
/// # Examples
/// ```
/// use geosmc_batch::{Engine, Isa};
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
    /// `isa` must be available on this CPU, and `lanes` 1 or one of `T`'s widths on it
    /// ([`Lanes::widths`]: `f64` 2 on the baseline, 4 on AVX2; `f32` 4 and 8).
    ///
    /// # Examples
    /// ```
    /// use geosmc_batch::{Engine, Isa};
    /// assert!(Engine::new::<f64>(2, Isa::Baseline).is_ok());
    /// assert_eq!(Engine::new::<f64>(16, Isa::Baseline).unwrap_err().param, "lanes");
    /// ```
    pub fn new<T: Lanes>(width: usize, isa: Isa) -> Result<Self, ParamError> {
        if !isa.available() {
            return Err(ParamError::new("isa", Rule::NotOneOf(Isa::NAMES)));
        }
        if width != 1 && !T::widths(isa).contains(&width) {
            let names = T::lane_names(isa);
            return Err(ParamError::new("lanes", Rule::NotOneOf(names)).got(width as f64));
        }
        Ok(Self { width, isa })
    }

    /// The default: [`Isa::best`] and its [`auto_width`](Lanes::auto_width).
    ///
    /// # Examples
    /// ```
    /// use geosmc_batch::{Engine, Lanes};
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
    /// use geosmc_batch::{Engine, Isa};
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
    /// use geosmc_batch::{Engine, Isa};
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
    /// use geosmc_batch::{Engine, Isa};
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
    /// use geosmc_batch::{Engine, Isa};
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
    /// use geosmc_batch::Engine;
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
