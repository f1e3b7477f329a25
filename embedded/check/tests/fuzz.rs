//! Hostile input through the C ABI: every constructor and every call returns a status for
//! any values (NaN, infinities, zeros, huge and tiny numbers, NULL), never panics, never
//! writes an output it refused, and a torque it accepts is finite.

#[path = "../../../tests/rust/common/mod.rs"]
mod common;

use core::ptr::{null, null_mut};

use geosmc_c::*;
use proptest::prelude::*;

fn arr<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    proptest::array::uniform(common::any_f64())
}

/// Mostly valid values, so that calls get past the constructors.
fn diag<const N: usize>(v: f64) -> [f64; N] {
    let n = (N as f64).sqrt() as usize;
    core::array::from_fn(|i| if i % (n + 1) == 0 { v } else { 0.0 })
}

const M: [f64; 9] = [
    3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
];

fn store() -> GeosmcControllerF64 {
    // SAFETY: an all-zero handle is the caller's uninitialized storage (its tag is 0).
    unsafe { core::mem::zeroed() }
}

fn known(s: GeosmcStatus) -> bool {
    let code = s as i32;
    let text = unsafe { core::ffi::CStr::from_ptr(geosmc_status_message(code)) };
    text.to_str().is_ok_and(|t| t != "not a geosmc status")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn every_constructor_refuses_or_builds(
        m in prop_oneof![Just(M), arr::<9>()], a in common::any_f64(), b in common::any_f64(), c in common::any_f64(),
        k4 in prop_oneof![Just(diag::<16>(3.0)), arr::<16>()],
        k3 in prop_oneof![Just(diag::<9>(2.0)), arr::<9>()],
        mode in -2i32..5,
    ) {
        let mut out = store();
        let mut err = GeosmcError { status: GeosmcStatus::Ok, param: [0; 24], message: [0; 104] };
        let statuses = unsafe {[
            geosmc_gsmc_init_f64(&mut out, m.as_ptr(), a, b, k4.as_ptr(), mode, c, &mut err),
            geosmc_euclidean_smc_init_f64(&mut out, m.as_ptr(), a, k4.as_ptr(), k4.as_ptr(), &mut err),
            geosmc_quaternion_pd_init_f64(&mut out, m.as_ptr(), a, k3.as_ptr(), &mut err),
            geosmc_hybrid_quaternion_init_f64(&mut out, m.as_ptr(), a, k3.as_ptr(), b, &mut err),
            geosmc_geometric_so3_init_f64(&mut out, m.as_ptr(), a, k3.as_ptr(), &mut err),
            geosmc_mrp_feedback_init_f64(&mut out, m.as_ptr(), a, k3.as_ptr(), b, c, mode, k3.as_ptr(), &mut err),
            geosmc_gsmc_init_f64(&mut out, null(), a, b, null(), mode, c, &mut err),
            geosmc_gsmc_init_f64(null_mut(), m.as_ptr(), a, b, k4.as_ptr(), mode, c, null_mut()),
        ]};
        for s in statuses {
            prop_assert!(known(s), "status {}", s as i32);
        }
        prop_assert_eq!(statuses[6], GeosmcStatus::NullPointer);
        prop_assert_eq!(statuses[7], GeosmcStatus::NullPointer);
    }

    #[test]
    fn a_torque_is_finite_or_refused(
        name in 0usize..geosmc_controller_count(),
        q in arr::<4>(), w in arr::<3>(), q_d in arr::<4>(), w_d in arr::<3>(),
        w_d_dot in arr::<3>(), t in common::any_f64(),
    ) {
        let mut c = store();
        let mut buf = [0 as core::ffi::c_char; 32];
        let mut tau = [7.0; 3];
        unsafe {
            prop_assert_eq!(geosmc_controller_name(name, buf.as_mut_ptr(), 32), GeosmcStatus::Ok);
            let s = geosmc_table1_init_f64(&mut c, buf.as_ptr(), M.as_ptr(), null_mut());
            prop_assert_eq!(s, GeosmcStatus::Ok);
            let s = geosmc_controller_torque_f64(
                &mut c, q.as_ptr(), w.as_ptr(), q_d.as_ptr(), w_d.as_ptr(), w_d_dot.as_ptr(), t,
                tau.as_mut_ptr(),
            );
            prop_assert!(known(s));
            if s == GeosmcStatus::Ok {
                prop_assert!(tau.iter().all(|x| x.is_finite()));
            } else {
                prop_assert_eq!(tau, [7.0; 3]);
            }
        }
    }

    #[test]
    fn a_rigid_body_step_is_finite_or_refused(
        m in prop_oneof![Just(M), arr::<9>()], q in arr::<4>(), w in arr::<3>(),
        tau in arr::<3>(), dt in common::any_f64(),
    ) {
        let mut body: GeosmcRigidBodyF64 = unsafe { core::mem::zeroed() };
        let (mut q1, mut w1) = ([7.0; 4], [7.0; 3]);
        unsafe {
            let made = geosmc_rigid_body_init_f64(&mut body, m.as_ptr(), null_mut());
            prop_assert!(known(made));
            let s = geosmc_rigid_body_step_f64(
                &mut body, q.as_ptr(), w.as_ptr(), tau.as_ptr(), dt, q1.as_mut_ptr(),
                w1.as_mut_ptr(),
            );
            prop_assert!(known(s));
            if made != GeosmcStatus::Ok {
                prop_assert_eq!(s, GeosmcStatus::NotInitialized);
            }
            if s == GeosmcStatus::Ok {
                prop_assert!(q1.iter().chain(&w1).all(|x| x.is_finite()));
            } else {
                prop_assert_eq!((q1, w1), ([7.0; 4], [7.0; 3]));
            }
        }
    }

    #[test]
    fn a_wheel_loop_is_finite_or_refused(
        m in prop_oneof![Just(M), arr::<9>()],
        axes in prop_oneof![Just([1.0, 1.0, 1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0, -1.0, 1.0]), arr::<12>()],
        limits in prop_oneof![Just([1.2e-3, 0.05, 600.0]), arr::<3>()],
        count in 0usize..6, fault in 0u32..3, wheel in 0u32..5, at in 0u64..3,
        q in arr::<4>(), w in arr::<3>(), speeds in arr::<4>(), tau_c in arr::<3>(),
        ext in arr::<3>(), dt in prop_oneof![Just(1e-3), common::any_f64()],
    ) {
        let mut wh: GeosmcWheelsF64 = unsafe { core::mem::zeroed() };
        let [j_s, u_max, w_max] = limits.map(|v| [v; 4]);
        let (mut h, mut u, mut tau) = ([7.0; 3], [7.0; 4], [7.0; 3]);
        let (mut q1, mut w1, mut s1) = ([7.0; 4], [7.0; 3], [7.0; 4]);
        unsafe {
            let made = geosmc_wheels_init_f64(
                &mut wh, m.as_ptr(), count, axes.as_ptr(), j_s.as_ptr(), u_max.as_ptr(),
                w_max.as_ptr(), null(), null(), null_mut(),
            );
            prop_assert!(known(made));
            prop_assert!(count <= 4 || made != GeosmcStatus::Ok);
            let failed = geosmc_wheels_fail_f64(&mut wh, wheel, at, fault);
            let moment = geosmc_wheels_momentum_f64(&mut wh, w.as_ptr(), speeds.as_ptr(), h.as_mut_ptr());
            let alloc = geosmc_wheels_allocate_f64(
                &mut wh, tau_c.as_ptr(), speeds.as_ptr(), 1, u.as_mut_ptr(), tau.as_mut_ptr(),
            );
            let step = geosmc_wheels_step_f64(
                &mut wh, q.as_ptr(), w.as_ptr(), speeds.as_ptr(), u_max.as_ptr(), ext.as_ptr(), dt,
                1, q1.as_mut_ptr(), w1.as_mut_ptr(), s1.as_mut_ptr(),
            );
            for s in [failed, moment, alloc, step] {
                prop_assert!(known(s));
                if made != GeosmcStatus::Ok {
                    prop_assert_eq!(s, GeosmcStatus::NotInitialized);
                }
            }
            let n = count.min(4);
            if moment == GeosmcStatus::Ok {
                prop_assert!(h.iter().all(|x| x.is_finite()));
            } else {
                prop_assert_eq!(h, [7.0; 3]);
            }
            if alloc == GeosmcStatus::Ok {
                prop_assert!(tau.iter().chain(&u[..n]).all(|x| x.is_finite()));
                prop_assert!(u[..n].iter().zip(&u_max).all(|(u, m)| u.abs() <= *m));
            } else {
                prop_assert_eq!((u, tau), ([7.0; 4], [7.0; 3]));
            }
            prop_assert!(u[n..].iter().all(|x| *x == 7.0));
            if step == GeosmcStatus::Ok {
                prop_assert!(q1.iter().chain(&w1).chain(&s1[..n]).all(|x| x.is_finite()));
            } else {
                prop_assert_eq!((q1, w1, s1), ([7.0; 4], [7.0; 3], [7.0; 4]));
            }
            prop_assert!(s1[n..].iter().all(|x| *x == 7.0));
        }
    }

    #[test]
    fn a_mekf_is_finite_or_refused(
        q0 in prop_oneof![Just([1.0, 0.0, 0.0, 0.0]), arr::<4>()],
        b0 in prop_oneof![Just([0.0; 3]), arr::<3>()],
        sigmas in prop_oneof![Just([1e-3, 1e-2, 1e-5, 1e-7]), arr::<4>()],
        w in arr::<3>(), dt in prop_oneof![Just(1e-3), common::any_f64()],
        q_m in arr::<4>(), r in prop_oneof![Just(diag::<9>(1e-9)), arr::<9>()],
        capture in any::<bool>(),
    ) {
        let mut f: GeosmcMekfF64 = unsafe { core::mem::zeroed() };
        let (mut q, mut b, mut sigma, mut w1, mut nis) = ([7.0; 4], [7.0; 3], [7.0; 6], [7.0; 3], 7.0);
        unsafe {
            let [a, bs, v, u] = sigmas;
            let made = geosmc_mekf_init_f64(&mut f, q0.as_ptr(), b0.as_ptr(), a, bs, v, u, null_mut());
            prop_assert!(known(made));
            let cap = if capture { geosmc_mekf_capture_f64(&mut f) } else { geosmc_mekf_estimate_f64(&mut f, null_mut(), null_mut(), null_mut()) };
            let step = geosmc_mekf_propagate_f64(&mut f, w.as_ptr(), dt);
            let update = geosmc_mekf_update_f64(&mut f, q_m.as_ptr(), r.as_ptr(), &mut nis);
            let est = geosmc_mekf_estimate_f64(&mut f, q.as_mut_ptr(), b.as_mut_ptr(), sigma.as_mut_ptr());
            let rate = geosmc_mekf_rate_f64(&mut f, w.as_ptr(), w1.as_mut_ptr());
            for s in [cap, step, update, est, rate] {
                prop_assert!(known(s));
                if made != GeosmcStatus::Ok && s != GeosmcStatus::NullPointer {
                    prop_assert_eq!(s, GeosmcStatus::NotInitialized);
                }
            }
            if update != GeosmcStatus::Ok {
                prop_assert_eq!(nis, 7.0);
            } else {
                prop_assert!(nis >= 0.0 && nis.is_finite());
            }
            if est == GeosmcStatus::Ok {
                // An accepted filter holds a finite estimate and a finite, non-negative σ.
                prop_assert!(q.iter().chain(&b).all(|x| x.is_finite()));
                prop_assert!(sigma.iter().all(|x| x.is_finite() && *x >= 0.0));
            } else {
                prop_assert_eq!((q, b, sigma), ([7.0; 4], [7.0; 3], [7.0; 6]));
            }
            if rate != GeosmcStatus::Ok {
                prop_assert_eq!(w1, [7.0; 3]);
            }
        }
    }
}
