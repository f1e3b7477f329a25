//! The controller registry: one line per law (in `controllers/mod.rs`) generates the module
//! declaration, the re-export, a variant of [`AnyController`](super::AnyController) and of
//! [`AnyLanes`](super::AnyLanes) (the same registry at a SIMD width, for the batch engine),
//! and their dispatch. The closed loop, Monte Carlo, the bindings and the benches all use that one enum,
//! so a new law needs no edit anywhere else in the core.

/// `registry! { /// doc \n module::Type, … }` — see the module documentation.
macro_rules! registry {
    ($( $(#[$doc:meta])* $module:ident :: $law:ident ),+ $(,)?) => {
        $(
            pub mod $module;
            pub use $module::$law;
        )+

        /// Every law of the registry, chosen at run time (a `match` per call, no allocation,
        /// no dynamic dispatch).
        ///
        /// # Examples
        /// ```
        /// use geosmc::{AnyController, Inertia};
        /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
        /// for name in AnyController::<f64>::NAMES {
        ///     let c = AnyController::table1(name, m_hat).unwrap();
        ///     assert_eq!(c.name(), *name);
        /// }
        /// # Ok::<(), geosmc::ParamError>(())
        /// ```
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum AnyController<T: RealField + Copy> {
            $( $(#[$doc])* $law($law<T>), )+
        }

        $(
            impl<T: RealField + Copy> From<$law<T>> for AnyController<T> {
                fn from(law: $law<T>) -> Self {
                    Self::$law(law)
                }
            }
        )+

        impl<T: RealField + Copy> AnyController<T> {
            /// The names of every law, in registry order.
            ///
            /// # Examples
            /// ```
            /// assert_eq!(geosmc::AnyController::<f64>::NAMES[..2], ["gsmc", "euclidean_smc"]);
            /// ```
            pub const NAMES: &'static [&'static str] =
                &[$( <$law<f64> as ControlLaw<f64>>::NAME ),+];

            /// What each law of the registry is and takes, in registry order: what the
            /// Python classes and the C constructors are generated from.
            ///
            /// # Examples
            /// ```
            /// let gsmc = &geosmc::AnyController::<f64>::LAWS[0];
            /// assert_eq!((gsmc.name, gsmc.class), ("gsmc", "GSMC"));
            /// assert_eq!(gsmc.params[0].name, "m0");
            /// ```
            pub const LAWS: &'static [LawInfo] = &[$(
                LawInfo {
                    name: <$law<f64> as ControlLaw<f64>>::NAME,
                    class: <$law<f64> as ControlLaw<f64>>::CLASS,
                    label: <$law<f64> as ControlLaw<f64>>::LABEL,
                    summary: <$law<f64> as ControlLaw<f64>>::SUMMARY,
                    params: <$law<f64> as ControlLaw<f64>>::PARAMS,
                }
            ),+];

            /// The law `name` with model `inertia` and the parameters `args`
            /// ([`ControlLaw::from_params`]); `None` for a name that is not in the registry.
            ///
            /// # Errors
            /// A name of `args` that is not a parameter of the law, or a value it refuses.
            ///
            /// # Examples
            /// ```
            /// use geosmc::controllers::params::Args;
            /// use geosmc::{AnyController, Inertia, Value};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// let given = [("lam", Some(Value::Scalar(0.2)))];
            /// let c = AnyController::from_params("gsmc", m_hat, &Args::new(&given)).unwrap()?;
            /// let mut lam = None;
            /// c.visit_params(&mut |n, v| if n == "lam" { lam = Some(v) });
            /// assert_eq!(lam, Some(Value::Scalar(0.2)));
            /// let typo = [("lambda", Some(Value::Scalar(0.2)))];
            /// let e = AnyController::from_params("gsmc", m_hat, &Args::new(&typo)).unwrap().unwrap_err();
            /// assert_eq!(e.to_string(), "lambda: is not known to this controller");
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            pub fn from_params(
                name: &str,
                inertia: Inertia<T>,
                args: &Args<'_, T>,
            ) -> Option<Result<Self, ParamError>> {
                $(
                    if name == <$law<T> as ControlLaw<T>>::NAME {
                        let params = <$law<T> as ControlLaw<T>>::PARAMS;
                        return Some(args.check(params).and_then(|()| {
                            <$law<T> as ControlLaw<T>>::from_params(inertia, args).map(Self::$law)
                        }));
                    }
                )+
                None
            }

            /// The law `name` with model `inertia` and the gains its name stands for; `None`
            /// for a name that is not in the registry.
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// assert!(AnyController::table1("gsmc", m_hat).is_some());
            /// assert!(AnyController::table1("pid", m_hat).is_none());
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[must_use]
            pub fn table1(name: &str, inertia: Inertia<T>) -> Option<Self> {
                $(
                    if name == <$law<T> as ControlLaw<T>>::NAME {
                        return Some(Self::$law(<$law<T> as ControlLaw<T>>::table1(inertia)));
                    }
                )+
                None
            }

            /// The law's name (`"gsmc"`).
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// assert_eq!(AnyController::table1("euclidean_smc", m_hat).unwrap().name(), "euclidean_smc");
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[must_use]
            pub fn name(&self) -> &'static str {
                match self {
                    $( Self::$law(_) => <$law<T> as ControlLaw<T>>::NAME, )+
                }
            }

            /// The law's label for plots and tables.
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// assert!(AnyController::table1("gsmc", m_hat).unwrap().label().contains("eq:CtrlS1"));
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[must_use]
            pub fn label(&self) -> &'static str {
                match self {
                    $( Self::$law(_) => <$law<T> as ControlLaw<T>>::LABEL, )+
                }
            }

            /// The controller's model `M̂` ([`ControlLaw::inertia`]).
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// assert_eq!(*AnyController::table1("gsmc", m_hat).unwrap().inertia(), m_hat);
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[must_use]
            pub fn inertia(&self) -> &Inertia<T> {
                match self {
                    $( Self::$law(c) => c.inertia(), )+
                }
            }

            /// The same law with another model ([`ControlLaw::with_inertia`]).
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::<f64>::identity() * 6.0)?;
            /// let c = AnyController::table1("gsmc", m_hat).unwrap().with_inertia(m_hat.scaled(0.7)?);
            /// assert!((c.inertia().lambda_min() - 4.2).abs() < 1e-12);
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[must_use]
            pub fn with_inertia(&self, inertia: Inertia<T>) -> Self {
                match self {
                    $( Self::$law(c) => Self::$law(c.with_inertia(inertia)), )+
                }
            }

            /// The law's parameters ([`ControlLaw::visit_params`]).
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// let mut names = Vec::new();
            /// AnyController::table1("euclidean_smc", m_hat).unwrap().visit_params(&mut |n, _| names.push(n));
            /// assert_eq!(names, ["m0", "lam", "k_s"]);
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            pub fn visit_params(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
                match self {
                    $( Self::$law(c) => c.visit_params(visit), )+
                }
            }

            /// The law's internal state ([`ControlLaw::visit_state`]).
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia, Value};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// let mut state = Vec::new();
            /// AnyController::table1("gsmc", m_hat).unwrap().visit_state(&mut |n, v| state.push((n, v)));
            /// assert_eq!(state, [("h", Value::Scalar(1.0))]);
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            pub fn visit_state(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
                match self {
                    $( Self::$law(c) => c.visit_state(visit), )+
                }
            }

            /// Calls `visitor` with the law itself, as its concrete type: code written against
            /// a generic [`ControlLaw`] (a law's constant, a loop compiled for one law) runs
            /// for whichever law this is.
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, ControlLaw, Inertia, LawVisitor};
            /// /// The name of a law, found through its type.
            /// struct Name;
            /// impl LawVisitor<f64> for Name {
            ///     type Output = &'static str;
            ///     fn visit<L: ControlLaw<f64>>(self, _law: &mut L) -> &'static str { L::NAME }
            /// }
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// let mut c = AnyController::table1("euclidean_smc", m_hat).unwrap();
            /// assert_eq!(c.visit(Name), "euclidean_smc");
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            pub fn visit<V: LawVisitor<T>>(&mut self, visitor: V) -> V::Output {
                match self {
                    $( Self::$law(c) => visitor.visit(c), )+
                }
            }

            /// Restores one state variable ([`ControlLaw::set_state`]).
            ///
            /// # Errors
            /// An unknown name, or a value the law refuses.
            ///
            /// # Examples
            /// ```
            /// use geosmc::{AnyController, Inertia, Value};
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// let mut c = AnyController::table1("euclidean_smc", m_hat).unwrap();
            /// assert!(c.set_state("h", Value::Scalar(-1.0)).is_err()); // the baseline has no sign
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            pub fn set_state(&mut self, name: &str, value: Value<T>) -> Result<(), ParamError> {
                match self {
                    $( Self::$law(c) => c.set_state(name, value), )+
                }
            }
        }

        /// Every law of the registry at a SIMD width `W` (the batch engine's lanes): the
        /// controllers of `W::LANES` runs of one law side by side. The batch engine compiles
        /// its loop once per width and instruction set with this enum as the controller,
        /// and the law is chosen inside the loop by a `match` per call, as
        /// [`AnyController`] does for the scalar loop; a new law adds its arm here and no
        /// copy of the loop.
        ///
        /// # Examples
        /// ```
        /// use geosmc::controllers::AnyLanes;
        /// use geosmc::{AnyController, Controller, Desired, Inertia};
        /// use nalgebra::{SimdValue, Vector3, Vector4};
        /// use simba::simd::AutoF64x2;
        /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
        /// let mut pd = AnyController::table1("quaternion_pd", m_hat).unwrap();
        /// let mut lanes = AnyLanes::<AutoF64x2>::from_lanes(&[pd, pd]).unwrap();
        /// // Two runs: lane 1 a quarter turn about x from the reference, lane 0 on it.
        /// let (c, s) = (0.5_f64.sqrt(), 0.5_f64.sqrt());
        /// let q = Vector4::new(AutoF64x2::new(1.0, c), AutoF64x2::new(0.0, s), AutoF64x2::splat(0.0), AutoF64x2::splat(0.0));
        /// let one = Vector4::new(1.0, 0.0, 0.0, 0.0);
        /// let d = Desired::new(one.map(AutoF64x2::splat), Vector3::zeros(), Vector3::zeros(), AutoF64x2::splat(0.0));
        /// let tau = lanes.command(&q, &Vector3::zeros(), &d).tau;
        /// let alone = pd.command(&Vector4::new(c, s, 0.0, 0.0), &Vector3::zeros(), &Desired::new(one, Vector3::zeros(), Vector3::zeros(), 0.0)).tau;
        /// assert_eq!((tau[0].extract(0), tau[0].extract(1)), (0.0, alone[0])); // lane 1 is that run, to the bit
        /// # Ok::<(), geosmc::ParamError>(())
        /// ```
        #[derive(Clone, Copy, Debug)]
        pub enum AnyLanes<W: SimdRealField + Copy> {
            $( $(#[$doc])* $law($law<W>), )+
        }

        impl<W: SimdRealField + Copy> AnyLanes<W>
        where
            W::Element: RealField + Copy,
        {
            /// `W::LANES` controllers side by side, lane `i` holding `lanes[i]`. `None` unless
            /// there is one per lane, all of one law, and they share what the law does not
            /// hold per lane ([`ControlLaw::lanes`]).
            ///
            /// # Examples
            /// ```
            /// use geosmc::controllers::AnyLanes;
            /// use geosmc::{AnyController, Inertia};
            /// use simba::simd::AutoF64x2;
            /// let m_hat = Inertia::new(nalgebra::Matrix3::identity() * 6.0)?;
            /// let (g, pd) = (AnyController::table1("gsmc", m_hat).unwrap(), AnyController::table1("quaternion_pd", m_hat).unwrap());
            /// assert!(AnyLanes::<AutoF64x2>::from_lanes(&[g, g]).is_some());
            /// assert!(AnyLanes::<AutoF64x2>::from_lanes(&[g, pd]).is_none()); // one law per batch
            /// assert!(AnyLanes::<AutoF64x2>::from_lanes(&[g]).is_none()); // one per lane
            /// # Ok::<(), geosmc::ParamError>(())
            /// ```
            #[must_use]
            pub fn from_lanes(lanes: &[AnyController<W::Element>]) -> Option<Self> {
                let n = lanes.len();
                if n != W::LANES || n > crate::lanes::MAX_LANES {
                    return None;
                }
                match lanes.first()? {
                    $(
                        AnyController::$law(first) => {
                            let mut laws = [*first; crate::lanes::MAX_LANES];
                            for (slot, c) in laws.iter_mut().zip(lanes) {
                                let AnyController::$law(l) = c else {
                                    return None;
                                };
                                *slot = *l;
                            }
                            <$law<W::Element> as ControlLaw<W::Element>>::lanes::<W>(&laws[..n])
                                .map(Self::$law)
                        }
                    )+
                }
            }
        }

        dispatch_controller!(
            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            AnyLanes<W: SimdRealField>, $($law),+
        );

        impl<T: RealField + Copy> Cast for AnyController<T> {
            type In<U: RealField + Copy> = AnyController<U>;

            /// The same law, its gains, model and state rounded to `U`.
            fn cast<U: RealField + Copy>(&self) -> AnyController<U> {
                match self {
                    $( Self::$law(c) => AnyController::$law(c.cast()), )+
                }
            }

            /// The model (`inertia_model`) and every parameter the law reports
            /// ([`AnyController::visit_params`]), by its API name.
            fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
                use crate::precision::kept;
                self.inertia().check_cast::<U>("inertia_model")?;
                let mut first = Ok(());
                self.visit_params(&mut |name, value| {
                    if first.is_ok() {
                        first = match value {
                            Value::Scalar(x) => kept::<T, U>(name, &[x]),
                            Value::Vector3(v) => kept::<T, U>(name, v.as_slice()),
                            Value::Matrix3(m) => kept::<T, U>(name, m.as_slice()),
                            Value::Matrix4(m) => kept::<T, U>(name, m.as_slice()),
                            Value::Text(_) => Ok(()),
                        };
                    }
                });
                first
            }
        }

        dispatch_controller!(#[inline] AnyController<T: RealField>, $($law),+);
    };
}

/// [`Controller`](super::Controller) for a registry enum: each call goes to the law of the
/// variant (`#[$inline]` on the per-sample calls).
macro_rules! dispatch_controller {
    (#[$inline:meta] $enum:ident<$t:ident: $bound:ident>, $($law:ident),+) => {
        impl<$t: $bound + Copy> Controller<$t> for $enum<$t> {
            #[$inline]
            fn command(
                &mut self,
                q: &Vector4<$t>,
                omega: &Vector3<$t>,
                desired: &Desired<$t>,
            ) -> Command<$t> {
                match self {
                    $( Self::$law(c) => c.command(q, omega, desired), )+
                }
            }

            #[$inline]
            fn command_with_momentum(
                &mut self,
                q: &Vector4<$t>,
                omega: &Vector3<$t>,
                momentum: &Vector3<$t>,
                desired: &Desired<$t>,
            ) -> Command<$t> {
                match self {
                    $( Self::$law(c) => c.command_with_momentum(q, omega, momentum, desired), )+
                }
            }

            #[$inline]
            fn diagnostics(
                &self,
                q: &Vector4<$t>,
                omega: &Vector3<$t>,
                desired: &Desired<$t>,
            ) -> Diagnostics<$t> {
                match self {
                    $( Self::$law(c) => c.diagnostics(q, omega, desired), )+
                }
            }

            fn reset(&mut self) {
                match self {
                    $( Self::$law(c) => c.reset(), )+
                }
            }
        }
    };
}
