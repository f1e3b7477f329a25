use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use std::hint::black_box;
fn main() {
    let which: String = std::env::args().nth(1).unwrap();
    let n: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    );
    let inertia = Inertia::new(m).unwrap();
    let model = Lagrangian::new(inertia, 6.0).unwrap();
    let mut g = Gsmc::new(model, 0.1, Matrix4::identity() * 3.0, SignMode::None).unwrap();
    let body = RigidBody::new(inertia);
    let mut reference = Reference::new(identity(), Profile::Constant(Vector3::new(0.0, 0.0, 0.1)));
    let d = reference.desired();
    let mut q = Vector4::new(0.5, 0.5, 0.5, 0.5);
    let mut w = Vector3::new(0.1, 0.2, 0.3);
    let mut acc = Vector3::zeros();
    for k in 0..n {
        match which.as_str() {
            "gsmc" => {
                acc += g.command(black_box(&q), black_box(&w), black_box(&d)).tau;
            }
            "err" => {
                acc += TrackingError::new(black_box(&q), black_box(&w), &d.q_d, &d.omega_d).v;
            }
            "rk4" => {
                let (a, b) = body.step(black_box(&q), black_box(&w), &Vector3::zeros(), 1e-3);
                q = a;
                w = b;
            }
            "ref" => {
                reference.advance(black_box(k as f64 * 1e-3));
                acc[0] += reference.desired().q_d[0];
            }
            "norm" => {
                q = geosmc::s3::normalize(black_box(&q)).unwrap();
            }
            _ => {}
        }
    }
    println!("{acc:?} {q:?}");
}
