//! Fuzzing the core (issue 5): arbitrary f64 inputs — NaN, ±∞, huge, tiny, subnormal — into
//! every constructor, map, controller and a few closed-loop steps. The core never panics:
//! constructors return `Err`, computations return values (possibly non-finite), and the
//! closed loop returns `SimulationError` when its state becomes non-finite.

use crate::common;

use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::*;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use proptest::prelude::*;

fn v3() -> impl Strategy<Value = Vector3<f64>> {
    proptest::array::uniform3(common::any_f64()).prop_map(Vector3::from)
}

fn v4() -> impl Strategy<Value = Vector4<f64>> {
    proptest::array::uniform4(common::any_f64()).prop_map(Vector4::from)
}

fn m3() -> impl Strategy<Value = Matrix3<f64>> {
    proptest::array::uniform9(common::any_f64()).prop_map(|a| Matrix3::from_row_slice(&a))
}

struct Nothing;
impl Recorder<f64> for Nothing {
    fn record(&mut self, _: &Sample<f64>) {}
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn maps_never_panic(a in v4(), b in v4(), w in v3()) {
        let _ = s3::qmul(&a, &b);
        let _ = s3::rotation(&a);
        let _ = s3::exp(&w);
        let _ = s3::log(&a);
        let _ = s3::normalize(&a);
        let g = Ts3::new(0.1).unwrap();
        let _ = g.mul(&Ts3Element::new(a, b), &Ts3Element::new(b, a));
        let _ = s3::unit(&a, "q");
        let _ = TrackingError::new(&a, &w, &b, &w);
    }

    #[test]
    fn constructors_refuse_or_accept_without_panic(m in m3(), m0 in common::any_f64(), lam in common::any_f64(), k in proptest::array::uniform16(common::any_f64())) {
        let k = Matrix4::from_row_slice(&k);
        if let Ok(inertia) = Inertia::new(m) {
            prop_assert!(inertia.lambda_min() > 0.0);
            let _ = inertia.scaled(lam);
            let _ = Lagrangian::clamped(inertia, m0);
            if let Ok(model) = Lagrangian::new(inertia, m0) {
                if let Ok(g) = Gsmc::new(model, lam, k) {
                    let _ = g.with_sign_mode(SignMode::Hysteresis, lam);
                }
                let _ = EuclideanSmc::new(model, k, k);
                let _ = model.qddot(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector4::zeros(), &Vector3::zeros(), &Vector4::zeros());
                for name in AnyController::<f64>::NAMES {
                    let law = AnyController::table1(name, inertia).unwrap();
                    let _ = law.with_inertia(inertia);
                }
            }
        }
        let _ = inertia::check_gain(k, "k");
        let _ = Options::from_duration(m0, lam);
        let _ = Ts3::new(lam);
    }

    #[test]
    fn controllers_and_loop_never_panic(q in v4(), w in v3(), qd in v4(), wd in v3(), dt in common::any_f64()) {
        let d = Desired::new(qd, wd, w, 0.0);
        let body = RigidBody::new(common::paper_inertia());
        let _ = body.step(&q, &w, &wd, dt);
        for (_, mut law) in common::every_law(common::paper_inertia()) {
            let _ = law.command(&q, &w, &d);
            let _ = law.diagnostics(&q, &w, &d);
            // The loop refuses bad options and references up front; with good ones it
            // returns Ok or a SimulationError. A panic fails the test.
            let reference = Profile::sinusoid(wd, w, dt).and_then(|p| Reference::new(qd, p));
            let options = Options::new(dt, 5)
                .map(|o| o.with_noise(NoiseLevel::PAPER, 1).with_noise_stream(2))
                .and_then(|o| o.with_disturbance(wd))
                .and_then(|o| o.with_tau_max(dt));
            if let (Ok(reference), Ok(options)) = (reference, options) {
                let _ = run(&body, &mut law, &reference, &q, &w, &options, &mut Nothing);
            }
        }
    }
}
