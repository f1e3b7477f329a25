//! The MEKF and the flight stage against independent truth: Farrenkopf's closed-form steady
//! state, the χ² bands of the NEES and the NIS over 1,000 Monte Carlo runs, the exact
//! delayed update (against applying the measurement at its time and replaying the gyro), the
//! Joseph form, the convergence of a constant bias, and `f32` against `f64`.

use geosmc::estimation::farrenkopf::steady_state;
use geosmc::estimation::{Flight, Mekf, MekfSettings};
use geosmc::noise::Noise;
use geosmc::s3::{exp, identity, qmul};
use geosmc::sensors::{Gyro, Sensors, StarTracker};
use nalgebra::{DMatrix, Matrix3, Vector3, Vector4};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

const DEG: f64 = core::f64::consts::PI / 180.0;

/// Runs the filter at rest (zero rate, innovations zero: the covariance does not depend on
/// the data) for `updates` measurement intervals of `substeps` gyro steps, and returns the
/// attitude and bias σ of axis `axis` before and after the last update.
fn at_rest<T: nalgebra::RealField + Copy>(
    sigma_v: f64,
    sigma_u: f64,
    r: Matrix3<f64>,
    interval: f64,
    substeps: usize,
    updates: usize,
    axis: usize,
) -> [f64; 4] {
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    let mut f = Mekf::<T>::new(
        identity(),
        Vector3::zeros(),
        c(1e-2),
        c(1e-3),
        c(sigma_v),
        c(sigma_u),
    );
    let dt = c(interval / substeps as f64);
    let r = r.map(c);
    let to = |x: T| -> f64 { x.to_subset().unwrap() };
    let mut out = [0.0; 4];
    for _ in 0..updates {
        for _ in 0..substeps {
            f.propagate(&Vector3::zeros(), dt);
        }
        out[0] = to(f.sigma_attitude()[axis]);
        out[2] = to(f.sigma_bias()[axis]);
        f.update(&f.attitude(), &r).expect("a positive-definite S");
        out[1] = to(f.sigma_attitude()[axis]);
        out[3] = to(f.sigma_bias()[axis]);
    }
    out
}

/// Farrenkopf's steady state, per axis of the star tracker's error: the cross-boresight
/// axes with `σ_c`, the boresight axis with `σ_b`, over a grid of gyro grades, star-tracker
/// grades, intervals and gyro steps per interval. In `f64` the filter and the closed form
/// solve the same Riccati equation, so they agree to the iteration's convergence (1e-6
/// asked); in `f32` to 1 %, the target.
#[test]
fn mekf_steady_state_is_farrenkopf() {
    let cases = [
        // (σ_v, σ_u, σ_c, σ_b, interval, substeps)
        (1e-5, 1e-7, 2e-5, 2e-4, 0.1, 10),
        (3e-5, 1e-6, 5e-5, 3e-4, 0.2, 20),
        (1e-4, 1e-6, 1e-4, 1e-3, 1.0, 10),
        (3e-6, 3e-8, 1e-5, 1e-4, 0.5, 5),
        (1e-5, 1e-6, 3e-6, 3e-5, 0.1, 100),
    ];
    for &(sv, su, sc, sb, interval, substeps) in &cases {
        let st = StarTracker::new(sc, sb, [0.0, 0.0, 1.0], interval).unwrap();
        let r = st.covariance::<f64>();
        for (axis, sn) in [(0, sc), (2, sb)] {
            let truth = steady_state(sv, su, sn, interval);
            let want = [
                truth.attitude_before,
                truth.attitude_after,
                truth.bias_before,
                truth.bias_after,
            ];
            let got = at_rest::<f64>(sv, su, r, interval, substeps, 20_000, axis);
            let got32 = at_rest::<f32>(sv, su, r, interval, substeps, 20_000, axis);
            for i in 0..4 {
                let rel = (got[i] / want[i] - 1.0).abs();
                let rel32 = (got32[i] / want[i] - 1.0).abs();
                assert!(
                    rel < 1e-6,
                    "f64 {i} of {:?} axis {axis}: {} vs {} ({rel:e})",
                    (sv, su, sc, sb, interval),
                    got[i],
                    want[i]
                );
                assert!(
                    rel32 < 1e-2,
                    "f32 {i} of {:?} axis {axis}: {} vs {} ({rel32:e})",
                    (sv, su, sc, sb, interval),
                    got32[i],
                    want[i]
                );
            }
        }
    }
}

/// The χ² quantile (Wilson & Hilferty's approximation, relative error below 1e-4 at the
/// thousands of degrees of freedom used here).
fn chi2_quantile(dof: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * dof);
    dof * (1.0 - a + z * a.sqrt()).powi(3)
}

/// The flight sensors of the consistency runs, with the run's own initial bias.
fn consistency_sensors(bias: [f64; 3], latency: usize) -> Sensors {
    Sensors {
        star_tracker: StarTracker::new(3e-5, 2e-4, [0.0, 0.6, 0.8], 0.1)
            .unwrap()
            .with_latency(latency),
        gyro: Gyro::new(2e-5, 5e-7, bias).unwrap(),
    }
}

/// NEES and NIS over 1,000 runs of the flight stage on a tumbling body (0.05 rad/s), each
/// with its initial attitude error and bias drawn from `P₀`: the run-averaged NEES (6
/// degrees of freedom) and NIS (3) lie in their two-sided 95 % χ² bands at ≥ 90 % of the
/// sampled times (a consistent filter: 95 %), and their averages over all times within the
/// band of one time. Both with and without a star-tracker latency.
#[test]
fn nees_and_nis_lie_in_their_chi_square_bands() {
    const RUNS: usize = 1000;
    let dt = 0.01;
    let steps = 2000; // 20 s, 200 star-tracker updates
    let omega = Vector3::new(0.03, -0.02, 0.035);
    let settings = MekfSettings::new(1e-3, 1e-4).unwrap();
    for latency in [0, 5] {
        let mut nees = vec![0.0; steps / 10];
        let mut nis = vec![0.0; steps / 10];
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for run in 0..RUNS {
            let bias: [f64; 3] = core::array::from_fn(|_| normal(&mut rng) * 1e-4);
            let flight = Flight::new(consistency_sensors(bias, latency), settings, dt).unwrap();
            let mut stage = Noise::flight(flight, 5, run as u64);
            let mut q = Vector4::new(0.6, 0.0, 0.8, 0.0);
            let step = exp(&(omega * dt));
            for k in 0..steps {
                stage.measure(&q, &omega);
                if k % 10 == latency {
                    let e = stage.estimate::<f64>().unwrap();
                    nees[k / 10] += e.nees / RUNS as f64;
                    assert!(!e.nis.is_nan(), "an update at step {k}");
                    nis[k / 10] += e.nis / RUNS as f64;
                }
                q = qmul(&q, &step);
            }
        }
        for (name, values, dof) in [("NEES", &nees, 6.0), ("NIS", &nis, 3.0)] {
            let n = RUNS as f64;
            let (lo, hi) = (
                chi2_quantile(dof * n, -1.959964) / n,
                chi2_quantile(dof * n, 1.959964) / n,
            );
            let inside = values.iter().filter(|v| (lo..=hi).contains(*v)).count();
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            eprintln!(
                "latency {latency}: {name} mean {mean:.4}, band [{lo:.4}, {hi:.4}], {inside}/{} inside",
                values.len()
            );
            assert!(
                inside * 10 >= values.len() * 9,
                "{name} with latency {latency}: {inside}/{} inside",
                values.len()
            );
            assert!(
                (lo..=hi).contains(&mean),
                "{name} with latency {latency}: mean {mean}"
            );
        }
    }
}

/// A measurement applied `L` samples after its capture (the cross-covariance update) gives
/// the covariance that applying it at its time and then propagating gives: the exact
/// delayed update of a linear filter (at rest, where the covariance is independent of the
/// data). And with no latency the update is the Joseph form `(I−KH)P(I−KH)ᵀ + KRKᵀ`.
#[test]
fn the_delayed_update_is_exact_and_the_update_is_joseph() {
    let r = StarTracker::new(3e-5, 2e-4, [0.0, 0.6, 0.8], 0.1)
        .unwrap()
        .covariance::<f64>();
    let start = || {
        let mut f = Mekf::new(identity(), Vector3::zeros(), 1e-3, 1e-4, 2e-5, 5e-7);
        for _ in 0..37 {
            f.propagate(&Vector3::zeros(), 0.01);
        }
        f
    };
    let (mut delayed, mut replayed) = (start(), start());
    delayed.capture();
    for _ in 0..5 {
        delayed.propagate(&Vector3::zeros(), 0.01);
    }
    delayed.update(&delayed.attitude(), &r).unwrap();
    replayed.update(&replayed.attitude(), &r).unwrap();
    for _ in 0..5 {
        replayed.propagate(&Vector3::zeros(), 0.01);
    }
    let (a, b) = (delayed.covariance(), replayed.covariance());
    assert!(
        (a - b).norm() <= 1e-12 * b.norm(),
        "{:e}",
        (a - b).norm() / b.norm()
    );

    // Joseph, written out with dynamic matrices.
    let mut f = start();
    f.propagate(&Vector3::new(0.1, -0.2, 0.3), 0.01);
    let p = DMatrix::from_column_slice(6, 6, f.covariance().as_slice());
    let mut h = DMatrix::zeros(3, 6);
    h.view_mut((0, 0), (3, 3))
        .copy_from(&DMatrix::identity(3, 3));
    let rr = DMatrix::from_column_slice(3, 3, r.as_slice());
    let s = &h * &p * h.transpose() + &rr;
    let k = &p * h.transpose() * s.clone().try_inverse().unwrap();
    let a = DMatrix::identity(6, 6) - &k * &h;
    let joseph = &a * &p * a.transpose() + &k * &rr * k.transpose();
    let q_m = qmul(&f.attitude(), &exp(&Vector3::new(1e-5, -2e-5, 3e-5)));
    f.update(&q_m, &r).unwrap();
    let got = DMatrix::from_column_slice(6, 6, f.covariance().as_slice());
    assert!(
        (&got - &joseph).norm() <= 1e-14 * joseph.norm(),
        "{:e}",
        (&got - &joseph).norm() / joseph.norm()
    );
    assert_eq!(got, got.transpose(), "P stays symmetric");
    assert!(got.cholesky().is_some(), "P stays positive definite");
}

/// A constant bias of 0.1 °/s per axis is learned from a 1° initial attitude error and a
/// zero bias estimate, with the filter started at those σ: after 100 s of a 10 Hz star
/// tracker and a 100 Hz gyro on a slewing body, the bias error is below 3σ of the filter and
/// below 1 % of the bias, and the attitude error below 3σ.
#[test]
fn a_constant_bias_is_learned() {
    let bias = [0.1 * DEG, -0.1 * DEG, 0.1 * DEG];
    let sensors = Sensors {
        star_tracker: StarTracker::new(3e-5, 2e-4, [0.0, 0.0, 1.0], 0.1).unwrap(),
        gyro: Gyro::new(2e-5, 0.0, bias).unwrap(),
    };
    let settings = MekfSettings::new(1.0 * DEG, 0.1 * DEG)
        .unwrap()
        .with_initial_error([1.0 * DEG / 3f64.sqrt(); 3])
        .unwrap();
    let dt = 0.01;
    let mut stage = Noise::flight(Flight::new(sensors, settings, dt).unwrap(), 3, 0);
    let omega = Vector3::new(0.02, 0.01, -0.03);
    let mut q = identity::<f64>();
    for _ in 0..10_000 {
        stage.measure(&q, &omega);
        q = qmul(&q, &exp(&(omega * dt)));
    }
    stage.measure(&q, &omega);
    let e = stage.estimate::<f64>().unwrap();
    for (i, b) in bias.iter().enumerate() {
        let db = (e.bias[i] - e.bias_hat[i]).abs();
        assert!(
            db < 3.0 * e.sigma_bias[i] && db < 1e-2 * b.abs(),
            "bias {i}: {db:e} (σ {:e})",
            e.sigma_bias[i]
        );
        assert!(
            e.attitude_error[i].abs() < 3.0 * e.sigma_attitude[i],
            "attitude {i}"
        );
    }
}

/// The same measurements through an `f32` and an `f64` filter: the estimates agree within
/// 5 % of the filter's own σ (so `f32` raises the error variance by at most 0.25 %), and the
/// σ to 1e-3 relative. `f32` rounds the quaternion at 6e-8 per step; measured: 2.0 % of σ
/// (the test prints it; 1.1 % before the propagation was written out for the Cortex-M).
#[test]
fn f32_filter_follows_f64() {
    let st = StarTracker::new(1e-4, 5e-4, [0.0, 0.0, 1.0], 0.1).unwrap();
    let r = st.covariance::<f64>();
    let mut f64f = Mekf::<f64>::new(identity(), Vector3::zeros(), 1e-3, 1e-4, 2e-5, 5e-7);
    let mut f32f = Mekf::<f32>::new(identity(), Vector3::zeros(), 1e-3, 1e-4, 2e-5, 5e-7);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let omega = Vector3::new(0.01, 0.02, -0.01);
    let bias = Vector3::new(1e-4, -5e-5, 2e-5);
    let mut q = identity::<f64>();
    for k in 1..=6000 {
        let noise = Vector3::from_fn(|_, _| normal(&mut rng) * 2e-4);
        let w_m = omega + bias + noise;
        f64f.propagate(&w_m, 0.01);
        f32f.propagate(&w_m.cast::<f32>(), 0.01);
        q = qmul(&q, &exp(&(omega * 0.01)));
        if k % 10 == 0 {
            let v = Vector3::from_fn(|_, _| normal(&mut rng) * 1e-4);
            let q_m = qmul(&q, &exp(&v));
            f64f.update(&q_m, &r).unwrap();
            f32f.update(&q_m.cast::<f32>(), &r.cast::<f32>()).unwrap();
        }
    }
    let sigma = f64f.sigma_attitude();
    let d = geosmc::s3::log(&qmul(
        &geosmc::s3::conj(&f64f.attitude()),
        &f32f.attitude().cast::<f64>(),
    ));
    let worst = (0..3).map(|i| d[i].abs() / sigma[i]).fold(0.0, f64::max);
    eprintln!(
        "f32 against f64: the attitude within {:.2} % of σ",
        100.0 * worst
    );
    for i in 0..3 {
        assert!(
            d[i].abs() < 5e-2 * sigma[i],
            "attitude {i}: {:e} vs σ {:e}",
            d[i],
            sigma[i]
        );
        let db = (f64f.bias()[i] - f64::from(f32f.bias()[i])).abs();
        assert!(db < 5e-2 * f64f.sigma_bias()[i], "bias {i}: {db:e}");
        let ds = (f64::from(f32f.sigma_attitude()[i]) / sigma[i] - 1.0).abs();
        assert!(ds < 1e-3, "σ {i}: {ds:e}");
    }
}
