//! Small checks of the core's building blocks that used to be unit tests inside the library
//! (the library is not built a second time as a test harness: `[lib] test = false`).

/// `geosmc::fixed`.
mod fixed {
    use geosmc::fixed::*;
    use nalgebra::{Matrix3, Matrix4, Matrix4x3, Vector3, Vector4};

    /// The same bits as nalgebra's products, on awkward values (the order of the sums).
    #[test]
    fn bits_equal_nalgebra() {
        let mut x = 0.123_456_789_f64;
        let mut next = || {
            x = (x * 3.7 + 0.31).fract();
            (x - 0.5) * 1e3_f64.powf(x - 0.5)
        };
        for _ in 0..1000 {
            let m3 = Matrix3::from_fn(|_, _| next());
            let m4 = Matrix4::from_fn(|_, _| next());
            let (a, b) = (
                Vector3::from_fn(|_, _| next()),
                Vector3::from_fn(|_, _| next()),
            );
            let v4 = Vector4::from_fn(|_, _| next());
            let m43 = Matrix4x3::from_fn(|_, _| next());
            assert_eq!(mat_vec(&m3, &a), m3 * a);
            assert_eq!(mat_vec(&m4, &v4), m4 * v4);
            assert_eq!(tr_mat_vec(&m43, &v4), m43.transpose() * v4);
            assert_eq!(dot(&v4, &m4.column(0).into_owned()), v4.dot(&m4.column(0)));
            assert_eq!(cross(&a, &b), a.cross(&b));
            assert_eq!(dot(&a, &b), a.dot(&b));
            assert_eq!((norm(&a), norm(&v4)), (a.norm(), v4.norm()));
            assert_eq!(mat_mat(&m3, &m3.transpose()), m3 * m3.transpose());
            assert_eq!(transpose(&m43), m43.transpose());
        }
    }
}

/// `geosmc::precision`.
mod precision {
    use geosmc::precision::*;
    use nalgebra::Matrix3;

    #[test]
    fn rounding_is_to_nearest_and_keeps_special_values() {
        assert_eq!(round::<f64, f32>(1.0 + 1e-12), 1.0);
        assert!(round::<f64, f32>(f64::NAN).is_nan());
        assert_eq!(round::<f64, f32>(f64::INFINITY), f32::INFINITY);
        assert_eq!(round::<f64, f32>(1e300), f32::INFINITY);
        let m = Matrix3::new(1.0, 0.1, 0.2, 0.1, 2.0, 0.3, 0.2, 0.3, 3.0);
        let m32 = m.map(round::<f64, f32>);
        assert_eq!(m32, m.map(|x| x as f32));
        assert_eq!(m32.map(round::<f32, f64>).map(round::<f64, f32>), m32);
    }
}

/// `geosmc::s3`.
mod s3 {
    use geosmc::s3::*;
    use nalgebra::{Vector3, Vector4};

    #[test]
    fn q_is_left_and_w_right_multiplication() {
        let a = Vector4::new(0.3, -0.1, 0.7, 0.2);
        let b = Vector4::new(-0.5, 0.4, 0.1, 0.9);
        assert!((qmat(&a) * b - qmul(&a, &b)).norm() < 1e-15);
        assert!((wmat(&b) * a - qmul(&a, &b)).norm() < 1e-15);
    }

    #[test]
    fn exp_small_angle_branch_is_continuous() {
        let t = Vector3::new(1e-4, -2e-4, 0.5e-4);
        let t2 = t * (1.0 + 1e-9);
        let (a, b) = (exp(&t), exp(&t2));
        assert!((a - b).norm() < 1e-12);
    }
}
