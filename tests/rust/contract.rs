//! The controller contract: what every law of the registry must do, checked over
//! `common::every_law` (every registry name with its Table 1 gains, plus the GSMC's sign
//! modes). A new law of the registry is checked here without any edit. The allocation and
//! f32 parts of the contract are in `alloc.rs` and `f32.rs`, the Python parts in
//! `tests/test_contract.py`.

use crate::common;

use common::{EPS, unit_quat, vec3};
use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::precision::Cast;
use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{Vector3, Vector4};
use proptest::prelude::*;

/// The torque that makes the body follow the reference exactly when it is on it
/// (`q = q_d`, `ω = ω_d`): Euler's equation eq:DynB solved for `ω̇ = ω̇_d`,
/// `τ = M̂ ω̇_d − (M̂ ω_d) × ω_d`.
fn feed_forward(m: &Inertia<f64>, w_d: &Vector3<f64>, w_d_dot: &Vector3<f64>) -> Vector3<f64> {
    let m = m.matrix();
    m * w_d_dot - (m * w_d).cross(w_d)
}

proptest! {
    /// On the reference the feedback vanishes and the torque is the feed-forward alone.
    /// Tolerance: q_e = q_d* ⊗ q_d = 1̄ to ~4ε, so ω_e ~ 8ε‖ω_d‖ and the feedback is a few ε
    /// times the gains; the feed-forward terms are ≤ λmax(M̂)(‖ω̇_d‖ + ‖ω_d‖²) and are
    /// rounded at ~16ε of that. `256 ε` times the sum of both covers them, while a missing
    /// or wrong feed-forward term is of order 1 here.
    #[test]
    fn on_the_reference_the_torque_is_the_feed_forward(
        q_d in unit_quat(), w_d in vec3(2.0), w_d_dot in vec3(2.0), (m, _) in common::any_inertia_and_m0()
    ) {
        let d = Desired::new(q_d, w_d, w_d_dot, 0.0);
        for (name, mut law) in common::every_law(m) {
            let tau = law.command(&q_d, &w_d, &d).tau;
            let expected = feed_forward(&m, &w_d, &w_d_dot);
            let scale = m.lambda_max() * (1.0 + w_d.norm() + w_d_dot.norm()).powi(2) * 10.0;
            prop_assert!(
                (tau - expected).norm() <= 256.0 * EPS * scale,
                "{name}: τ = {tau:?}, feed-forward {expected:?}"
            );
            if let Some(s) = law.diagnostics(&q_d, &w_d, &d).s {
                prop_assert!(s.norm() <= 64.0 * EPS * (1.0 + w_d.norm()), "{name}: s = {s:?}");
            }
        }
    }

    /// `diagnostics` never changes the state, `reset` restores the initial state, and a
    /// command is a function of the state and its arguments.
    #[test]
    fn diagnostics_is_pure_and_reset_restores(
        q in unit_quat(), w in vec3(1.0), q_d in unit_quat(), w_d in vec3(0.5)
    ) {
        let m = common::paper_inertia();
        let d = Desired::new(q_d, w_d, Vector3::zeros(), 0.0);
        // q0,e < 0: the start that makes a sign-switching law switch.
        let flipped = -q;
        for (name, fresh) in common::every_law(m) {
            let mut law = fresh;
            let _ = law.command(&q, &w, &d);
            let _ = law.command(&flipped, &w, &d);
            let before = law;
            let diag = law.diagnostics(&q, &w, &d);
            prop_assert_eq!(law, before, "{}: diagnostics changed the state", name);
            prop_assert_eq!(law.diagnostics(&q, &w, &d), diag, "{}: diagnostics not repeatable", name);
            // The law rebuilt from what it reports (its parameters, then its state) is the
            // same law: a parameter or a state variable left out of the reports fails here.
            let mut given = Vec::new();
            law.visit_params(&mut |n, v| given.push((n, Some(v))));
            let args = geosmc::controllers::params::Args::new(&given);
            let mut twin = AnyController::from_params(law.name(), *law.inertia(), &args)
                .expect("a registry name")
                .expect("the reported parameters are valid");
            let mut state = Vec::new();
            law.visit_state(&mut |n, v| state.push((n, v)));
            for (n, v) in state {
                twin.set_state(n, v).expect("the reported state is valid");
            }
            prop_assert_eq!(format!("{twin:?}"), format!("{law:?}"), "{}: rebuilt from its reports", name);
            prop_assert_eq!(law.command(&q, &w, &d), twin.command(&q, &w, &d), "{}", name);
            law.reset();
            prop_assert_eq!(law, fresh, "{}: reset did not restore the initial state", name);
        }
    }
}

/// `with_inertia` replaces the model and keeps the gains and the state; with the law's own
/// model it is the identity.
#[test]
fn with_inertia_keeps_gains_and_state() {
    let m = common::paper_inertia();
    let bigger = m.scaled(1.3).unwrap();
    let q = Vector4::new(-0.9, 0.3, (1.0f64 - 0.81 - 0.09).sqrt(), 0.0);
    let d = Desired::new(identity(), Vector3::zeros(), Vector3::zeros(), 0.0);
    for (name, mut law) in common::every_law(m) {
        let _ = law.command(&q, &Vector3::zeros(), &d);
        assert_eq!(law.with_inertia(*law.inertia()), law, "{name}");
        let other = law.with_inertia(bigger);
        assert_eq!(*other.inertia(), bigger, "{name}");
        let (mut a, mut b) = (Vec::new(), Vec::new());
        law.visit_state(&mut |n, v| a.push((n, v)));
        other.visit_state(&mut |n, v| b.push((n, v)));
        assert_eq!(a, b, "{name}: the state changed");
        let (mut a, mut b) = (Vec::new(), Vec::new());
        law.visit_params(&mut |n, v| a.push((n, v)));
        other.visit_params(&mut |n, v| b.push((n, v)));
        // m0 may be clamped into the new model's range; every other gain is kept.
        a.retain(|(n, _)| *n != "m0");
        b.retain(|(n, _)| *n != "m0");
        assert_eq!(a, b, "{name}: the gains changed");
    }
}

/// Parameters have distinct, non-empty names; restoring the reported state gives the same
/// law; an unknown state name is refused.
#[test]
fn params_and_state_describe_the_law() {
    let m = common::paper_inertia();
    let q = Vector4::new(-0.9, 0.3, (1.0f64 - 0.81 - 0.09).sqrt(), 0.0);
    let d = Desired::new(identity(), Vector3::zeros(), Vector3::zeros(), 0.0);
    for (name, mut law) in common::every_law(m) {
        let mut names = Vec::new();
        law.visit_params(&mut |n, _| names.push(n));
        assert!(names.iter().all(|n| !n.is_empty()), "{name}");
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(
            unique.len(),
            names.len(),
            "{name}: repeated parameter names {names:?}"
        );
        let _ = law.command(&q, &Vector3::zeros(), &d);
        let mut state = Vec::new();
        law.visit_state(&mut |n, v| state.push((n, v)));
        let mut restored = law;
        restored.reset();
        for (n, v) in state {
            restored.set_state(n, v).unwrap();
        }
        assert_eq!(restored, law, "{name}: state round trip");
        assert!(
            law.set_state("no such state", Value::Scalar(1.0)).is_err(),
            "{name}"
        );
    }
}

/// A law's parameters are described once ([`ControlLaw::PARAMS`]) and every API builds the
/// law from them ([`AnyController::from_params`]): the reported parameters are the described
/// ones, in order; building from them gives the same law (the Python pickle and
/// `with_inertia`); building from nothing gives the Table 1 law; a name that is not a
/// parameter is refused.
#[test]
fn from_params_rebuilds_every_law_from_its_described_parameters() {
    use geosmc::controllers::params::{Args, Kind};
    let m = common::paper_inertia();
    for (name, law) in common::every_law(m) {
        let info = AnyController::<f64>::LAWS
            .iter()
            .find(|l| l.name == law.name())
            .expect("every law is described");
        assert_eq!(info.label, law.label(), "{name}");
        let mut given = Vec::new();
        law.visit_params(&mut |n, v| given.push((n, Some(v))));
        let described: Vec<_> = info.params.iter().map(|p| p.name).collect();
        let reported: Vec<_> = given.iter().map(|(n, _)| *n).collect();
        let mut in_order = described.iter().filter(|n| reported.contains(n));
        assert!(
            reported.iter().all(|n| in_order.next() == Some(n)),
            "{name}: reported {reported:?}, described {described:?}"
        );
        // An absent optional parameter or limit (MRP's `Ki`, `integral_limit`) is the only
        // one a law may leave out.
        for p in info.params.iter().filter(|p| !reported.contains(&p.name)) {
            assert!(
                matches!(p.kind, Kind::Optional | Kind::Limit),
                "{name}: {} is not reported",
                p.name
            );
        }
        let rebuilt = AnyController::from_params(info.name, m, &Args::new(&given));
        assert_eq!(
            rebuilt,
            Some(Ok(law)),
            "{name}: rebuilt from its parameters"
        );
        if !name.contains('/') {
            let default = AnyController::from_params(info.name, m, &Args::none());
            assert_eq!(default, Some(Ok(law)), "{name}: no parameter is Table 1");
        }
        let typo = [("no_such_gain", Some(Value::Scalar(1.0)))];
        let refused = AnyController::from_params(info.name, m, &Args::new(&typo)).unwrap();
        assert_eq!(refused.unwrap_err().rule, Rule::Unknown, "{name}");
    }
    assert!(AnyController::from_params("pid", m, &Args::none()).is_none());
}

/// Every law casts to f32 by rounding each of its numbers: the name and the mode are kept,
/// each parameter and state value is the f64 one rounded, the model too, and casting to f64
/// and back changes nothing (f64 holds every f32).
#[test]
fn cast_rounds_every_number_of_the_law() {
    fn rounded(v: Value<f64>) -> Value<f32> {
        match v {
            Value::Scalar(x) => Value::Scalar(x as f32),
            Value::Vector3(x) => Value::Vector3(x.map(|x| x as f32)),
            Value::Matrix3(x) => Value::Matrix3(x.map(|x| x as f32)),
            Value::Matrix4(x) => Value::Matrix4(x.map(|x| x as f32)),
            Value::Text(t) => Value::Text(t),
        }
    }
    let m = common::paper_inertia();
    for (name, law) in common::every_law(m) {
        let single: AnyController<f32> = law.cast();
        assert_eq!(single.name(), law.name());
        let (mut a, mut b) = (Vec::new(), Vec::new());
        law.visit_params(&mut |n, v| a.push((n, rounded(v))));
        single.visit_params(&mut |n, v| b.push((n, v)));
        law.visit_state(&mut |n, v| a.push((n, rounded(v))));
        single.visit_state(&mut |n, v| b.push((n, v)));
        // By `Debug` text: the MRP law's `t_prev` is NaN before its first command.
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{name}");
        assert_eq!(
            single.inertia().matrix(),
            &law.inertia().matrix().map(|x| x as f32),
            "{name}"
        );
        let again: AnyController<f32> = single.cast::<f64>().cast();
        assert_eq!(format!("{again:?}"), format!("{single:?}"), "{name}");
        assert_eq!(
            format!("{:?}", law.cast::<f64>()),
            format!("{law:?}"),
            "{name}"
        );
    }
}

/// Keeps the last sample.
struct Last(Option<Sample<f64>>);
impl Recorder<f64> for Last {
    fn record(&mut self, s: &Sample<f64>) {
        self.0 = Some(*s);
    }
}

/// Every law converges on the paper's Table 1 run (ideal, 100 s, dt = 1 ms): the attitude
/// error, sign-free `min ‖q_e ∓ 1̄‖`, falls below 1e-2 from √2 (each law's own stability
/// claim is tested with its law, and its rate depends on its gains; this is the common
/// floor).
#[test]
fn every_law_converges_on_the_table1_run() {
    let m = common::paper_inertia();
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    let q0 = Vector4::new(0.0, u[0], u[1], u[2]);
    let reference = Reference::new(
        identity(),
        Profile::constant(Vector3::new(0.0, 0.0, 0.1)).unwrap(),
    )
    .unwrap();
    let options = Options::from_duration(100.0, 1e-3)
        .unwrap()
        .with_record_every(100_000)
        .unwrap();
    for (name, mut law) in common::every_law(m) {
        let mut last = Last(None);
        run(
            &RigidBody::new(m),
            &mut law,
            &reference,
            &q0,
            &Vector3::zeros(),
            &options,
            &mut last,
        )
        .unwrap();
        let x = last.0.unwrap();
        let err = x.q_err.min((x.q_e + identity::<f64>()).norm());
        assert!(err < 1e-2, "{name}: attitude error {err:e} at 100 s");
    }
}
