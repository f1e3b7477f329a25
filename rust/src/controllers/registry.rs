//! The controller registry: one line per law (in `controllers/mod.rs`) generates the module
//! declaration, the re-export, a variant of [`AnyController`](super::AnyController) and its
//! dispatch. The closed loop, Monte Carlo, the bindings and the benches all use that one enum,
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

        impl<T: RealField + Copy> Cast for AnyController<T> {
            type In<U: RealField + Copy> = AnyController<U>;

            /// The same law, its gains, model and state rounded to `U`.
            fn cast<U: RealField + Copy>(&self) -> AnyController<U> {
                match self {
                    $( Self::$law(c) => AnyController::$law(c.cast()), )+
                }
            }
        }

        impl<T: RealField + Copy> Controller<T> for AnyController<T> {
            #[inline]
            fn command(
                &mut self,
                q: &Vector4<T>,
                omega: &Vector3<T>,
                desired: &Desired<T>,
            ) -> Command<T> {
                match self {
                    $( Self::$law(c) => c.command(q, omega, desired), )+
                }
            }

            #[inline]
            fn diagnostics(
                &self,
                q: &Vector4<T>,
                omega: &Vector3<T>,
                desired: &Desired<T>,
            ) -> Diagnostics<T> {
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
