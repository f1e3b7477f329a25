//! The sampled-data closed loop (NOTES, "Sampled-data loop"). Each step of length `dt`:
//! measure (with noise if enabled), compute `τ` once, saturate it if a limit is set, hold it
//! over the step (zero-order hold) with the disturbance added, advance the plant with RK4,
//! renormalize `q`. The energy integral is then exact: `E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½`.
//!
//! Nothing here allocates: samples go to a [`Recorder`] the caller owns and has sized.

use nalgebra::{convert, RealField, Vector3, Vector4};

use crate::controller::Controller;
use crate::noise::Noise;
use crate::plant::Plant;
use crate::reference::Reference;
use crate::s3::{conj, identity, qmul};
use crate::tracking::TrackingError;

/// What the loop does besides the plant and the controller.
#[derive(Clone, Debug)]
pub struct Options<T: RealField + Copy> {
    /// The sample time `dt > 0` (s).
    pub dt: T,
    /// The number of steps `N`; the run covers `[0, N dt]`.
    pub steps: usize,
    /// Record every `k`-th sample (`k ≥ 1`): samples `0, k, 2k, …` up to `N`.
    pub record_every: usize,
    /// The measurement noise, if any.
    pub noise: Option<Noise>,
    /// A constant disturbance torque added to the applied torque (N m), unknown to the
    /// controller.
    pub disturbance: Vector3<T>,
    /// The actuator limit `|τ_i| ≤ τ_max` (N m), if any.
    pub tau_max: Option<T>,
}

/// One recorded sample of the loop at `t_k = k dt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<T: RealField + Copy> {
    /// The step index `k`.
    pub step: usize,
    /// `t_k` (s).
    pub t: T,
    /// The true attitude `q(t_k)`.
    pub q: Vector4<T>,
    /// The true body rate `ω(t_k)` (rad/s).
    pub omega: Vector3<T>,
    /// The desired attitude `q_d(t_k)`.
    pub q_d: Vector4<T>,
    /// The desired rate `ω_d(t_k)` (rad/s).
    pub omega_d: Vector3<T>,
    /// The torque applied over `[t_k, t_k + dt)` (after the limit; without the disturbance).
    pub tau: Vector3<T>,
    /// The controller's sliding variable at the true state.
    pub s: Vector4<T>,
    /// The sliding variable the controller computed from the measurement.
    pub s_measured: Vector4<T>,
    /// The true tracking error `q_e = q_d⁻¹ ⊗ q` (eq:qErr).
    pub q_e: Vector4<T>,
    /// The true rate error `ω_e = ω − Rᵀ(q_e) ω_d`.
    pub omega_e: Vector3<T>,
    /// The controller's sign `h` after this sample (Remark 1; `+1` without sign switching).
    pub h: T,
    /// `‖q_e − 1̄‖` of the true state.
    pub q_err: T,
    /// `‖q_e − 1̄‖` of the measured state.
    pub q_err_measured: T,
    /// `E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½`.
    pub energy: T,
}

/// Receives the recorded samples.
pub trait Recorder<T: RealField + Copy> {
    /// Called for each recorded sample, in order.
    fn record(&mut self, sample: &Sample<T>);
}

/// The state of the loop became non-finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationError<T> {
    /// The step at which it was detected.
    pub step: usize,
    /// Its time (s).
    pub t: T,
}

/// The number of samples [`run`] records: `⌊N / k⌋ + 1`.
#[must_use]
pub fn recorded_samples(steps: usize, record_every: usize) -> usize {
    steps / record_every.max(1) + 1
}

/// `‖q_e − 1̄‖` of `(q, q_d)`, `q_e = q_d⁻¹ ⊗ q`.
fn attitude_error<T: RealField + Copy>(q: &Vector4<T>, q_d: &Vector4<T>) -> T {
    (qmul(&conj(q_d), q) - identity::<T>()).norm()
}

fn finite<T: RealField + Copy, const N: usize>(v: &nalgebra::SVector<T, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Runs the loop from `(q0, ω0)` at `t = 0` for `options.steps` steps and returns the final
/// `(q, ω)`. The controller and the reference are reset first.
#[allow(clippy::too_many_arguments)]
pub fn run<T, P, C, R>(
    plant: &P,
    controller: &mut C,
    reference: &mut Reference<T>,
    q0: &Vector4<T>,
    omega0: &Vector3<T>,
    options: &mut Options<T>,
    recorder: &mut R,
) -> Result<(Vector4<T>, Vector3<T>), SimulationError<T>>
where
    T: RealField + Copy,
    P: Plant<T> + ?Sized,
    C: Controller<T> + ?Sized,
    R: Recorder<T> + ?Sized,
{
    controller.reset();
    reference.reset();
    let dt = options.dt;
    let every = options.record_every.max(1);
    let (mut q, mut omega) = (*q0, *omega0);
    let mut energy_sq = T::zero();
    for k in 0..=options.steps {
        let t: T = convert::<f64, T>(k as f64) * dt;
        let desired = reference.desired();
        let (q_m, omega_m) = match options.noise.as_mut() {
            Some(noise) => noise.measure(&q, &omega),
            None => (q, omega),
        };
        let cmd = controller.command(&q_m, &omega_m, &desired);
        let mut tau = cmd.tau;
        if let Some(limit) = options.tau_max {
            tau = tau.map(|v| v.clamp(-limit, limit));
        }
        if !finite(&tau) {
            return Err(SimulationError { step: k, t });
        }
        if k % every == 0 {
            let noisy = options.noise.is_some();
            let truth = match cmd.error {
                Some(e) if !noisy => e,
                _ => TrackingError::new(&q, &omega, &desired.q_d, &desired.omega_d),
            };
            let q_err = (truth.q_e - identity::<T>()).norm();
            recorder.record(&Sample {
                step: k,
                t,
                q,
                omega,
                q_d: desired.q_d,
                omega_d: desired.omega_d,
                tau,
                s: if noisy {
                    controller.sliding_variable(&q, &omega, &desired)
                } else {
                    cmd.s
                },
                s_measured: cmd.s,
                q_e: truth.q_e,
                omega_e: truth.omega_e,
                h: controller.sign(),
                q_err,
                q_err_measured: if noisy {
                    attitude_error(&q_m, &desired.q_d)
                } else {
                    q_err
                },
                energy: energy_sq.sqrt(),
            });
        }
        if k == options.steps {
            break;
        }
        (q, omega) = plant.advance(&q, &omega, &(tau + options.disturbance), dt);
        if !finite(&q) || !finite(&omega) {
            return Err(SimulationError {
                step: k + 1,
                t: convert::<f64, T>((k + 1) as f64) * dt,
            });
        }
        energy_sq += tau.norm_squared() * dt;
        reference.advance(convert::<f64, T>((k + 1) as f64) * dt);
    }
    Ok((q, omega))
}
