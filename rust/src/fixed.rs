//! Small fixed-size products written out: `M v`, `Mᵀ v`, `A B`, `Mᵀ`, the cross and dot
//! products, and the element-wise `a + b`, `a − b`, `a s` and `−a`.
//!
//! nalgebra's generic products give the same numbers, but at SIMD widths the compiler often
//! leaves them out of line. Then a step dispatched to AVX2 or AVX-512 (`#[target_feature]`)
//! calls the baseline (SSE2) copy of each product through memory, and the lanes serialize:
//! that was most of the batch engine's lost speed (`objdump` of the dispatched step showed a
//! call per product). These are `#[inline(always)]` on x86-64 and aarch64, so the whole step is
//! compiled for the dispatched features. On Thumb the compiler decides (inlining everything
//! cost 650 instructions per step on the Cortex-M4F).
//!
//! They also build their results from arrays: nalgebra's `zeros()` goes through a generic
//! iterator that the compiler left out of line at SIMD widths (58 % of a batched step's time
//! in `perf`).
//!
//! The element-wise operators are there for the same reason: nalgebra's `+`, `−`, `*` and
//! `*=` on vectors of lanes are generic functions of its own, which a build with parallel
//! codegen units (the README's `pip install .`) placed apart from the loop and could not
//! inline. In the AVX2 f32 × 8 loop, 25 such calls per step were 17 % of its time in `perf`
//! (benches/README.md, "The ideal loop by stage"). The equations that the batch engine runs
//! use these; the rest of the core keeps nalgebra's operators.
//!
//! The sums run in nalgebra's order (`(m₀v₀ + m₁v₁) + m₂v₂`, a column at a time), so the
//! scalar results are the same bits as before.

use nalgebra::{ArrayStorage, SMatrix, SVector, SimdRealField, Vector3};

/// `M v` for an `R×C` matrix, each entry `((m_{i0} v_0 + m_{i1} v_1) + …)`.
///
/// # Examples
/// ```
/// use geosmc::fixed::mat_vec;
/// use nalgebra::{Matrix3, Vector3};
/// let m = Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// let v = Vector3::new(0.5, -1.0, 2.0);
/// assert_eq!(mat_vec(&m, &v), m * v);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn mat_vec<T: SimdRealField + Copy, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
    v: &SVector<T, C>,
) -> SVector<T, R> {
    // Loops, not closures: a closure is not covered by `inline(always)`, and at 16 lanes the
    // compiler left one out of line. Constant bounds unroll completely. A column at a time
    // (each entry's sum in the same order): the vectorizer then groups the lanes of one entry,
    // where a row at a time it gathered across entries in the f32 × 8 loop (7 % fewer
    // instructions there, benches/README.md).
    let mut out = [T::zero(); R];
    for (i, o) in out.iter_mut().enumerate() {
        *o = m[(i, 0)] * v[0];
    }
    for j in 1..C {
        for (i, o) in out.iter_mut().enumerate() {
            *o += m[(i, j)] * v[j];
        }
    }
    SVector::from(out)
}

/// `Mᵀ v` for an `R×C` matrix, in nalgebra's order for `m.transpose() * v`.
///
/// # Examples
/// ```
/// use geosmc::fixed::tr_mat_vec;
/// use nalgebra::{Matrix4x3, Vector4};
/// let m = Matrix4x3::from_fn(|i, j| (i * 3 + j) as f64 * 0.3 - 1.0);
/// let v = Vector4::new(0.5, -1.0, 2.0, 0.25);
/// assert_eq!(tr_mat_vec(&m, &v), m.transpose() * v);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn tr_mat_vec<T: SimdRealField + Copy, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
    v: &SVector<T, R>,
) -> SVector<T, C> {
    let mut out = [T::zero(); C];
    for (j, o) in out.iter_mut().enumerate() {
        let mut acc = m[(0, j)] * v[0];
        for i in 1..R {
            acc += m[(i, j)] * v[i];
        }
        *o = acc;
    }
    SVector::from(out)
}

/// `aᵀ b`, in nalgebra's order for `a.dot(&b)` (sizes 2 to 4).
///
/// # Examples
/// ```
/// use geosmc::fixed::dot;
/// use nalgebra::Vector4;
/// let (a, b) = (Vector4::new(1.0, 2.0, 3.0, 4.0), Vector4::new(0.1, -0.2, 0.3, 1e-3));
/// assert_eq!(dot(&a, &b), a.dot(&b));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn dot<T: SimdRealField + Copy, const N: usize>(a: &SVector<T, N>, b: &SVector<T, N>) -> T {
    if N == 4 {
        // nalgebra pairs the four products: (a₀b₀ + a₂b₂) + (a₁b₁ + a₃b₃).
        return (a[0] * b[0] + a[2] * b[2]) + (a[1] * b[1] + a[3] * b[3]);
    }
    let mut acc = a[0] * b[0];
    for i in 1..N {
        acc += a[i] * b[i];
    }
    acc
}

/// `A B`, a column of `B` at a time as nalgebra's product does.
///
/// # Examples
/// ```
/// use geosmc::fixed::mat_mat;
/// use nalgebra::Matrix3;
/// let a = Matrix3::from_fn(|i, j| (i * 3 + j) as f64 * 0.3 - 1.0);
/// let b = Matrix3::from_fn(|i, j| (i + 2 * j) as f64 * 0.7 - 0.9);
/// assert_eq!(mat_mat(&a, &b), a * b);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn mat_mat<T: SimdRealField + Copy, const R: usize, const K: usize, const C: usize>(
    a: &SMatrix<T, R, K>,
    b: &SMatrix<T, K, C>,
) -> SMatrix<T, R, C> {
    let mut out = [[T::zero(); R]; C];
    for (j, o) in out.iter_mut().enumerate() {
        let mut col = [T::zero(); K];
        for (k, c) in col.iter_mut().enumerate() {
            *c = b[(k, j)];
        }
        *o = mat_vec(a, &SVector::from(col)).into();
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}

/// `Mᵀ`.
///
/// # Examples
/// ```
/// use geosmc::fixed::transpose;
/// use nalgebra::Matrix3;
/// let a = Matrix3::from_fn(|i, j| (i * 3 + j) as f64);
/// assert_eq!(transpose(&a), a.transpose());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn transpose<T: SimdRealField + Copy, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
) -> SMatrix<T, C, R> {
    let mut out = [[T::zero(); C]; R];
    for (i, col) in out.iter_mut().enumerate() {
        for (j, x) in col.iter_mut().enumerate() {
            *x = m[(i, j)];
        }
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}

/// The `A` entries of `x` from `start` (`x.fixed_rows::<A>(start)`, built from an array; past
/// the end, zeros).
///
/// # Examples
/// ```
/// use geosmc::fixed::rows;
/// use nalgebra::{SVector, Vector3};
/// let x = SVector::<f64, 7>::from_fn(|i, _| i as f64);
/// assert_eq!(rows::<f64, 3, 7>(&x, 4), Vector3::new(4.0, 5.0, 6.0));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn rows<T: SimdRealField + Copy, const A: usize, const N: usize>(
    x: &SVector<T, N>,
    start: usize,
) -> SVector<T, A> {
    // A loop, not `array::from_fn` (a closure, left out of line at SIMD widths).
    let mut out = [T::zero(); A];
    for (i, o) in out.iter_mut().enumerate() {
        if let Some(v) = x.get(start + i) {
            *o = *v;
        }
    }
    SVector::from(out)
}

/// `‖v‖ = √(vᵀv)`, as nalgebra's `norm` (sizes 2 to 4).
///
/// # Examples
/// ```
/// use geosmc::fixed::norm;
/// use nalgebra::Vector4;
/// let v = Vector4::new(0.1, -0.7, 0.3, 2.0);
/// assert_eq!(norm(&v), v.norm());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn norm<T: SimdRealField + Copy, const N: usize>(v: &SVector<T, N>) -> T {
    dot(v, v).simd_sqrt()
}

/// `a × b`.
///
/// # Examples
/// ```
/// use geosmc::fixed::cross;
/// use nalgebra::Vector3;
/// let (a, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.25, 4.0));
/// assert_eq!(cross(&a, &b), a.cross(&b));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn cross<T: SimdRealField + Copy>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )
}

/// `a + b`, entry by entry (vectors and matrices). Loops, not closures, as in [`mat_vec`].
///
/// # Examples
/// ```
/// use geosmc::fixed::add;
/// use nalgebra::Vector3;
/// let (a, b) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.25, 4.0));
/// assert_eq!(add(&a, &b), a + b);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn add<T: SimdRealField + Copy, const R: usize, const C: usize>(
    a: &SMatrix<T, R, C>,
    b: &SMatrix<T, R, C>,
) -> SMatrix<T, R, C> {
    let mut out = [[T::zero(); R]; C];
    for (j, column) in out.iter_mut().enumerate() {
        for (i, o) in column.iter_mut().enumerate() {
            *o = a[(i, j)] + b[(i, j)];
        }
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}

/// `a − b`, entry by entry (vectors and matrices).
///
/// # Examples
/// ```
/// use geosmc::fixed::sub;
/// let m = nalgebra::Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.5);
/// assert_eq!(sub(&m, &m.transpose()), m - m.transpose());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn sub<T: SimdRealField + Copy, const R: usize, const C: usize>(
    a: &SMatrix<T, R, C>,
    b: &SMatrix<T, R, C>,
) -> SMatrix<T, R, C> {
    let mut out = [[T::zero(); R]; C];
    for (j, column) in out.iter_mut().enumerate() {
        for (i, o) in column.iter_mut().enumerate() {
            *o = a[(i, j)] - b[(i, j)];
        }
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}

/// `a s`: each entry times the scalar `s` (nalgebra's `a * s`).
///
/// # Examples
/// ```
/// use geosmc::fixed::scale;
/// let v = nalgebra::Vector4::new(1.0, -2.0, 0.5, 3.0);
/// assert_eq!(scale(&v, 0.3), v * 0.3);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn scale<T: SimdRealField + Copy, const R: usize, const C: usize>(
    a: &SMatrix<T, R, C>,
    s: T,
) -> SMatrix<T, R, C> {
    let mut out = [[T::zero(); R]; C];
    for (j, column) in out.iter_mut().enumerate() {
        for (i, o) in column.iter_mut().enumerate() {
            *o = a[(i, j)] * s;
        }
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}

/// `−a`, entry by entry.
///
/// # Examples
/// ```
/// use geosmc::fixed::neg;
/// let v = nalgebra::Vector3::new(1.0, -2.0, 0.0);
/// assert_eq!(neg(&v), -v);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn neg<T: SimdRealField + Copy, const R: usize, const C: usize>(
    a: &SMatrix<T, R, C>,
) -> SMatrix<T, R, C> {
    let mut out = [[T::zero(); R]; C];
    for (j, column) in out.iter_mut().enumerate() {
        for (i, o) in column.iter_mut().enumerate() {
            *o = -a[(i, j)];
        }
    }
    SMatrix::from_array_storage(ArrayStorage(out))
}
