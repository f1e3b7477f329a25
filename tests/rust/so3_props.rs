//! The maps of SO(3) (`geosmc::so3`): hat and vee invert each other, R(q) and its quaternion
//! invert each other up to the sign of q (the double cover), and Lee's attitude error is
//! `2 q0,e q⃗_e`, which vanishes at 180°.
//!
//! Tolerances: products of unit-size matrices round at a few ε per entry; Shepperd's method
//! divides by a square root ≥ ½ and loses at most a few ε more; 64 ε covers both.

use crate::common;

use common::{EPS, max_abs, unit_quat, vec3};
use geosmc::s3::{qmul, vec_part};
use geosmc::so3::{attitude_error, from_rotation, hat, rotation, vee};
use nalgebra::Vector4;
use proptest::prelude::*;

proptest! {
    #[test]
    fn vee_inverts_hat(u in vec3(5.0)) {
        prop_assert_eq!(vee(&hat(&u)), u);
    }

    #[test]
    fn quaternion_of_the_rotation_is_the_quaternion_up_to_sign(q in unit_quat()) {
        let back = from_rotation(&rotation(&q));
        prop_assert!(back[0] >= 0.0);
        // ±q are the same rotation; at q0 = 0 (180°) either sign has q0 ≥ 0.
        let err = max_abs(&(back - q)).min(max_abs(&(back + q)));
        prop_assert!(err <= 64.0 * EPS, "{back:?} vs {q:?}");
        prop_assert!(max_abs(&(rotation(&back) - rotation(&q))) <= 64.0 * EPS);
    }

    #[test]
    fn lees_attitude_error_is_twice_q0_times_the_vector_part(q in unit_quat(), q_d in unit_quat()) {
        let e_r = attitude_error(&rotation(&q), &rotation(&q_d));
        let q_e = qmul(&geosmc::s3::conj(&q_d), &q);
        let expected = vec_part(&q_e) * (2.0 * q_e[0]);
        prop_assert!(max_abs(&(e_r - expected)) <= 64.0 * EPS, "{e_r:?} vs {expected:?}");
    }
}

#[test]
fn the_attitude_error_vanishes_at_every_half_turn() {
    for axis in [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [0.48, -0.6, 0.64]] {
        let q = Vector4::new(0.0, axis[0], axis[1], axis[2]);
        let e_r = attitude_error(&rotation(&q), &nalgebra::Matrix3::identity());
        assert!(e_r.norm() < 8.0 * EPS, "{e_r:?}");
        // Shepperd's method at 180°: the axis comes back (up to sign).
        let back = from_rotation(&rotation(&q));
        assert!(
            (back - q).norm() < 8.0 * EPS || (back + q).norm() < 8.0 * EPS,
            "{back:?}"
        );
    }
}
