//! A Monte Carlo [`Study`] in SIMD lanes, for the batch engine (`geosmc_batch`): runs side by
//! side, each lane equal to its scalar run to the bit, and the metrics recorded at the batch's
//! width. Generic here and compiled nowhere in the core: the batch engine instantiates it
//! once per (width, instruction set, precision), and is its only caller.

use nalgebra::{RealField, SimdBool, SimdRealField, Vector3, Vector4, convert};

use super::{COS_1_DEG, Metrics, MetricsRecorder, Outcome, Previous, RunSpec, Study};
use crate::actuators::drive::WheelDrive;
use crate::any_vehicle::{Outlined, VehicleLanes, WheelCalls};
use crate::closed_loop::{LaneRecorders, Lanes, Sample, run_lanes};
use crate::controllers::{AnyController, AnyLanes};
use crate::fixed::{dot, norm};
use crate::inertia::Inertia;
use crate::lanes::{MAX_LANES, extract, gather_matrix};
use crate::noise::Noise;
use crate::plant::RigidBody;
use crate::reference::Reference;
use crate::s3::identity;

/// [`MetricsRecorder`] at the batch's width: lane `i` keeps the running metrics of run `i`,
/// with the same arithmetic as the scalar recorder and its branches as lane masks, so
/// [`lane`](Self::lane) gives the scalar recorder's state to the bit. (Recording lane by lane
/// would take each sample apart into scalars at every step: most of a batched step's time.)
#[derive(Clone, Copy, Debug)]
pub(crate) struct MetricsLanes<W: SimdRealField + Copy> {
    t_005: W,
    t_001: W,
    t_2deg: W,
    t_s: Option<W>,
    peak_tau_sq: W,
    energy: W,
    q_err: W,
    q_e: Vector4<W>,
    travel: W,
    tau_variation: W,
    switches: [u64; MAX_LANES],
    last: Option<(W, Vector3<W>, Option<W>, W)>,
}

impl<W: SimdRealField + Copy> Default for MetricsLanes<W> {
    fn default() -> Self {
        let z = W::zero();
        Self {
            t_005: z,
            t_001: z,
            t_2deg: z,
            t_s: None,
            peak_tau_sq: z,
            energy: z,
            q_err: z,
            q_e: identity(),
            travel: z,
            tau_variation: z,
            switches: [0; MAX_LANES],
            last: None,
        }
    }
}

impl<W: SimdRealField + Copy> MetricsLanes<W>
where
    W::Element: RealField + Copy,
{
    /// The scalar recorder of lane `lane`, as if it had recorded that lane's samples.
    #[must_use]
    pub(crate) fn lane(&self, lane: usize) -> MetricsRecorder<W::Element> {
        let x = |v: W| v.extract(lane);
        let zero = nalgebra::zero::<W::Element>();
        MetricsRecorder {
            m: Metrics {
                q_err_final: x(self.q_err),
                attitude_err_final: zero,
                angle_final_deg: zero,
                t_last_angle_above_2deg: x(self.t_2deg),
                t_last_q_err_above_005: x(self.t_005),
                t_last_q_err_above_001: x(self.t_001),
                t_last_s_above_001: self.t_s.map(x),
                peak_tau: zero,
                energy_final: x(self.energy),
                travel: x(self.travel),
                switches: self.switches.get(lane).copied().unwrap_or(0),
                tau_variation: x(self.tau_variation),
            },
            last: self.last.map(|(t, tau, h, rate)| Previous {
                t: x(t),
                tau: extract(&tau, lane),
                h: h.map(x),
                rate: x(rate),
            }),
            peak_tau_sq: x(self.peak_tau_sq),
            last_q_e: extract(&self.q_e, lane),
        }
    }

    /// [`MetricsRecorder`]'s `record`, lane-wise.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub(crate) fn record(&mut self, x: &Sample<W>) {
        let (c005, c001): (W, W) = (convert(0.05), convert(0.01));
        self.t_005 = x.t.select(x.q_err.simd_gt(c005), self.t_005);
        self.t_001 = x.t.select(x.q_err.simd_gt(c001), self.t_001);
        let cos_1: W = convert(COS_1_DEG);
        self.t_2deg = x.t.select(x.q_e[0].simd_abs().simd_lt(cos_1), self.t_2deg);
        if let Some(s) = x.diagnostics.s {
            let last = self.t_s.unwrap_or_else(W::zero);
            self.t_s = Some(x.t.select(dot(&s, &s).simd_gt(c001 * c001), last));
        }
        self.peak_tau_sq = self.peak_tau_sq.simd_max(dot(&x.tau, &x.tau));
        self.energy = x.energy;
        self.q_err = x.q_err;
        self.q_e = x.q_e;
        let rate = norm(&x.omega_e);
        let h = x.diagnostics.h;
        if let Some((t, tau, h_prev, rate_prev)) = self.last {
            self.travel += (rate + rate_prev) * (x.t - t) * convert::<f64, W>(0.5);
            self.tau_variation += norm(&(x.tau - tau));
            let flips = match (h, h_prev) {
                (Some(a), Some(b)) => a.simd_ne(b).bitmask(),
                (None, None) => 0,
                _ => u64::MAX,
            };
            for (lane, n) in self.switches.iter_mut().enumerate().take(W::LANES) {
                *n += flips >> lane & 1;
            }
        }
        self.last = Some((x.t, x.tau, h, rate));
    }
}

/// [`MetricsLanes`] that stop their runs once `halt()` says so (asked every 1024 steps).
struct HaltingLanes<'a, W: SimdRealField + Copy> {
    inner: MetricsLanes<W>,
    halt: &'a (dyn Fn() -> bool + Sync),
}

impl<W: SimdRealField + Copy> LaneRecorders<W> for HaltingLanes<'_, W>
where
    W::Element: RealField + Copy,
{
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn record(&mut self, sample: &Sample<W>, _active: u32) {
        self.inner.record(sample);
    }

    fn stop(&mut self, _lane: usize, step: usize) -> bool {
        step % 1024 == 0 && (self.halt)()
    }

    fn estimates(&self) -> bool {
        false
    }
}

impl<T: RealField + Copy> Study<T> {
    /// The runs `indices` side by side in the SIMD lanes of `W` (one index per lane): the
    /// batch engine. Each outcome equals [`run_until`](Self::run_until)'s for its index, to
    /// the bit. Returns `false`, with `out` untouched, if the lanes cannot be formed (the
    /// wrong number of indices or outcomes, more than [`MAX_LANES`] lanes, or a reference
    /// start that is refused); run those
    /// indices one by one then.
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::{Draw, Spread, Study};
    /// use geosmc::{AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// use simba::simd::AutoF64x2;
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let spread = Spread::new(Draw::Uniform, Draw::Uniform)?.with_inertia_spread(0.1)?;
    /// let options = Options::from_duration(2.0, 1e-2)?;
    /// let study = Study::new(m, AnyController::table1("gsmc", m).unwrap(), spread,
    ///     Profile::constant(Vector3::new(0.0, 0.0, 0.1))?, options, 7);
    /// let mut out = [study.run(0), study.run(0)];
    /// assert!(study.run_lanes::<AutoF64x2>(&[4, 5], &|| false, &mut out));
    /// assert_eq!((out[0], out[1]), (study.run(4), study.run(5)));
    /// assert!(!study.run_lanes::<AutoF64x2>(&[4], &|| false, &mut out[..1])); // one index per lane
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    ///
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn run_lanes<W>(
        &self,
        indices: &[u64],
        halt: &(dyn Fn() -> bool + Sync),
        out: &mut [Outcome<T>],
    ) -> bool
    where
        W: SimdRealField<Element = T> + Copy,
    {
        self.run_lanes_on::<W, Outlined>(Outlined, indices, halt, out)
    }

    /// [`run_lanes`](Self::run_lanes) with the wheel stage called through `stage` (the batch
    /// engine's, compiled for the instruction set of its loop).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::WheelDrive, wheels::{WheeledBody, Wheels}};
    /// use geosmc::monte_carlo::{Draw, Spread, Study};
    /// use geosmc::any_vehicle::Outlined;
    /// use geosmc::{AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// use simba::simd::AutoF64x2;
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let drive = WheelDrive::new(WheeledBody::new(m, Wheels::pyramid(0.6, 0.01, 0.05, 600.0)?)?, &[0.0; 4])?;
    /// let study = Study::new(m, AnyController::table1("gsmc", m).unwrap(), Spread::new(Draw::Uniform, Draw::Uniform)?,
    ///     Profile::constant(Vector3::new(0.0, 0.0, 0.1))?, Options::from_duration(2.0, 1e-2)?, 7)
    ///     .with_wheels(drive)?;
    /// let mut out = [study.run(0), study.run(0)];
    /// assert!(study.run_lanes_on::<AutoF64x2, _>(Outlined, &[4, 5], &|| false, &mut out));
    /// assert_eq!((out[0], out[1]), (study.run(4), study.run(5))); // each lane is its scalar run
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn run_lanes_on<W, S>(
        &self,
        stage: S,
        indices: &[u64],
        halt: &(dyn Fn() -> bool + Sync),
        out: &mut [Outcome<T>],
    ) -> bool
    where
        W: SimdRealField<Element = T> + Copy,
        S: WheelCalls<W>,
    {
        let n = W::LANES;
        let fits = n <= MAX_LANES && indices.len() == n && out.len() == n;
        let (Some(&first), true) = (indices.first(), fits) else {
            return false;
        };
        let index = |lane: usize| indices.get(lane).copied().unwrap_or(first);
        let nominal = self.controller.inertia();
        let specs: [RunSpec<T>; MAX_LANES] =
            core::array::from_fn(|lane| self.spread.draw(nominal, self.seed, index(lane)));
        let mut references = [Reference::new(specs[0].q_d0, self.profile); MAX_LANES];
        for (lane, r) in references.iter_mut().enumerate().take(n) {
            *r = Reference::new(specs[lane].q_d0, self.profile);
        }
        let Ok(fallback) = references[0] else {
            return false;
        };
        if references[..n].iter().any(Result::is_err) {
            return false;
        }
        let mut references: [Reference<T>; MAX_LANES] =
            core::array::from_fn(|lane| references[lane].unwrap_or(fallback));
        // One call of the loop with or without noise (each call site is one more inlined copy
        // of the whole loop): without noise the generators' slice is empty.
        let mut noise: [Option<Noise>; MAX_LANES] =
            core::array::from_fn(|lane| self.options.noise_source(index(lane)));
        let mut generators: Option<[Noise; MAX_LANES]> = noise[0].clone().map(|n0| {
            core::array::from_fn(|lane| noise[lane].take().unwrap_or_else(|| n0.clone()))
        });
        let noise_lanes: &mut [Noise] = match generators.as_mut() {
            Some(g) => &mut g[..n],
            None => &mut [],
        };
        // Every run flies the same body (the model M̂ is what varies): its lanes are copies.
        let vehicle = match &self.wheels {
            Some(d) => {
                let drives = [*d; MAX_LANES];
                let Ok(drive) = WheelDrive::<W>::gather(&drives[..n]) else {
                    return false;
                };
                VehicleLanes::Wheels(drive, stage)
            }
            None => {
                let plants = [self.plant; MAX_LANES];
                let Some(plant) = Inertia::<W>::from_lanes(&plants[..n]) else {
                    return false;
                };
                VehicleLanes::Rigid(RigidBody::new(plant))
            }
        };
        // Each run's controller: the nominal law with that run's model `M̂`, packed into the
        // registry's lanes (the law is chosen inside the loop, not by a copy of it).
        let laws: [AnyController<T>; MAX_LANES] =
            core::array::from_fn(|lane| self.controller.with_inertia(specs[lane].inertia_model));
        let Some(mut controller) = AnyLanes::<W>::from_lanes(&laws[..n]) else {
            return false;
        };
        let mut recorders = HaltingLanes::<W> {
            inner: MetricsLanes::default(),
            halt,
        };
        let start = Ok((identity(), Vector3::zeros()));
        let mut results = [start; MAX_LANES];
        let q0: Vector4<W> = gather_matrix(|lane| specs[lane].q0);
        let omega0: Vector3<W> = gather_matrix(|lane| specs[lane].omega0);
        let lanes = Lanes {
            references: &mut references[..n],
            noise: noise_lanes,
            recorders: &mut recorders,
            results: &mut results[..n],
        };
        if run_lanes(
            &vehicle,
            &mut controller,
            &q0,
            &omega0,
            &self.options,
            lanes,
        )
        .is_err()
        {
            return false;
        }
        for lane in 0..n {
            out[lane] = Outcome {
                index: indices[lane],
                spec: specs[lane],
                metrics: recorders
                    .inner
                    .lane(lane)
                    .finished(results[lane], &self.options),
            };
        }
        true
    }
}
