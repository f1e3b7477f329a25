//! The batch of width L (issue "Batched lanes", first slice: the plant): `L` runs side by
//! side in SIMD lanes (simba's `AutoSimd`), each lane equal to the scalar run of the same
//! arguments bit for bit. Lanes differ in inertia, state and torque; one lane is far from
//! unit norm (the careful renormalization path) while the others take the fast one.

use crate::common;

use geosmc::{Inertia, RigidBody};
use nalgebra::{SimdRealField, SimdValue, Vector3, Vector4};
use proptest::prelude::*;
use simba::simd::{AutoF32x8, AutoF64x2, AutoF64x4, AutoF64x8};

/// One lane's run: inertia, q0 (not necessarily unit), ω0, a held torque.
type Lane = (Inertia<f64>, Vector4<f64>, Vector3<f64>, Vector3<f64>);

fn lane() -> impl Strategy<Value = Lane> {
    (
        common::inertia(),
        prop_oneof![
            common::unit_quat(),
            common::unit_quat().prop_map(|q| q * 3.0)
        ],
        common::vec3(2.0),
        common::vec3(1.0),
    )
}

fn pack<T, E, const N: usize>(v: &[nalgebra::SVector<E, N>]) -> nalgebra::SVector<T, N>
where
    T: SimdValue<Element = E> + nalgebra::Scalar + Copy,
    E: nalgebra::Scalar + Copy,
{
    nalgebra::SVector::from_fn(|i, _| {
        let mut x = T::splat(v[0][i]);
        for (lane, w) in v.iter().enumerate() {
            x.replace(lane, w[i]);
        }
        x
    })
}

/// Steps `lanes` runs side by side at width `T::LANES` and one by one in `E`, and compares
/// every lane after every step, bit for bit.
fn lanes_equal_scalar<T, E>(lanes: &[Lane], convert: impl Fn(f64) -> E, steps: usize)
where
    T: SimdRealField<Element = E> + SimdValue<Element = E> + Copy,
    E: nalgebra::RealField + Copy,
{
    let inertia = |m: &Inertia<f64>| Inertia::<E>::new(m.matrix().map(&convert)).unwrap();
    let scalar: Vec<RigidBody<E>> = lanes
        .iter()
        .map(|l| RigidBody::new(inertia(&l.0)))
        .collect();
    let models: Vec<Inertia<E>> = scalar.iter().map(|b| b.inertia).collect();
    let batch = RigidBody::new(Inertia::<T>::from_lanes(&models).unwrap());
    let mut q: Vec<Vector4<E>> = lanes.iter().map(|l| l.1.map(&convert)).collect();
    let mut w: Vec<Vector3<E>> = lanes.iter().map(|l| l.2.map(&convert)).collect();
    let tau: Vec<Vector3<E>> = lanes.iter().map(|l| l.3.map(&convert)).collect();
    let (mut qb, mut wb, taub) = (
        pack::<T, E, 4>(&q),
        pack::<T, E, 3>(&w),
        pack::<T, E, 3>(&tau),
    );
    let dt = convert(1e-3);
    for k in 0..steps {
        (qb, wb) = batch.step(&qb, &wb, &taub, T::splat(dt));
        for (i, body) in scalar.iter().enumerate() {
            (q[i], w[i]) = body.step(&q[i], &w[i], &tau[i], dt);
            let (ql, wl) = (qb.map(|c| c.extract(i)), wb.map(|c| c.extract(i)));
            let same =
                |a: &[E], b: &[E]| a.iter().zip(b).all(|(x, y)| x == y || (nan(x) && nan(y)));
            assert!(
                same(ql.as_slice(), q[i].as_slice()) && same(wl.as_slice(), w[i].as_slice()),
                "lane {i} of {} differs from its scalar run at step {k}",
                T::LANES
            );
        }
    }
}

/// NaN, the one value that is not equal to itself.
fn nan<E: PartialOrd>(x: &E) -> bool {
    x.partial_cmp(x).is_none()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn every_lane_equals_its_scalar_run(lanes in prop::collection::vec(lane(), 8)) {
        lanes_equal_scalar::<AutoF64x2, f64>(&lanes[..2], |x| x, 200);
        lanes_equal_scalar::<AutoF64x4, f64>(&lanes[..4], |x| x, 200);
        lanes_equal_scalar::<AutoF64x8, f64>(&lanes, |x| x, 200);
        lanes_equal_scalar::<AutoF32x8, f32>(&lanes, |x| x as f32, 200);
    }
}

#[test]
fn a_lane_that_cannot_be_normalized_stays_as_the_scalar_run_leaves_it() {
    let m = common::paper_inertia();
    let ok = (
        m,
        Vector4::new(1.0, 0.0, 0.0, 0.0),
        Vector3::new(0.1, 0.2, 0.3),
        Vector3::zeros(),
    );
    let zero = (m, Vector4::zeros(), Vector3::zeros(), Vector3::zeros());
    let nan = (
        m,
        Vector4::new(f64::NAN, 0.0, 0.0, 0.0),
        Vector3::zeros(),
        Vector3::zeros(),
    );
    lanes_equal_scalar::<AutoF64x4, f64>(&[ok, zero, nan, ok], |x| x, 5);
}
