//! A law's constructor parameters, declared once on the law's fields (`#[derive(Law)]`):
//! their names, kinds, defaults and documentation ([`Param`], the law's
//! [`ControlLaw::PARAMS`]), what each field type is in the API ([`Field`], [`Choice`]), what
//! holds the model ([`Model`]), and the one constructor every API calls
//! ([`ControlLaw::from_params`], which applies the defaults and the rules). The Python classes
//! (`python/geosmc/_laws.py`) and the C constructors (`embedded/capi/src/laws.rs`) are
//! generated from this description (`scripts/generate_laws.py`), so a new law writes its
//! parameters nowhere else.
//!
//! [`ControlLaw::PARAMS`]: super::ControlLaw::PARAMS
//! [`ControlLaw::from_params`]: super::ControlLaw::from_params

use nalgebra::{Matrix3, Matrix4, RealField, Vector3};

use super::Value;
use crate::error::{ParamError, Rule, finite};
use crate::inertia::Inertia;

/// What kind of value a parameter takes, and so how each API passes it.
///
/// # Examples
/// ```
/// use geosmc::controllers::params::Kind;
/// assert_eq!(Kind::Gain3.name(), "gain3");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number (Python `float`; C `T`).
    Real,
    /// A real number that may be absent: the feature it sets is then off (Python `None`; C 0).
    Optional,
    /// A limit that may be absent, meaning no limit (Python `None` or `inf`; C `INFINITY`).
    Limit,
    /// A 3-vector (Python an array of 3; C 3 values, `NULL` for absent).
    Vector3,
    /// A 3×3 gain: a positive scalar `k` for `k I3`, or the matrix (C: 9 values, row-major).
    Gain3,
    /// A 4×4 gain: a positive scalar `k` for `k I4`, or the matrix (C: 16 values, row-major).
    Gain4,
    /// One of a fixed set of names (Python `str`; C the index of the name, an `int32_t`).
    Choice(&'static [&'static str]),
}

impl Kind {
    /// The kind's name for the generators (`"real"`, `"optional"`, `"limit"`, `"vector3"`,
    /// `"gain3"`, `"gain4"`, `"choice"`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Kind;
    /// assert_eq!(Kind::Choice(&["a", "b"]).name(), "choice");
    /// ```
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Self::Real => "real",
            Self::Optional => "optional",
            Self::Limit => "limit",
            Self::Vector3 => "vector3",
            Self::Gain3 => "gain3",
            Self::Gain4 => "gain4",
            Self::Choice(_) => "choice",
        }
    }
}

/// One constructor parameter of a law, after the model `inertia`.
///
/// # Examples
/// ```
/// use geosmc::{ControlLaw, Gsmc};
/// let lam = Gsmc::<f64>::PARAMS.iter().find(|p| p.name == "lam").unwrap();
/// assert_eq!(lam.default, "0.1");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Param {
    /// The name in every API (`"lam"`, `"k_r"`); the C API spells it in lower case.
    pub name: &'static str,
    /// Its kind.
    pub kind: Kind,
    /// The default as a Python literal (`"0.1"`, `"'none'"`), or `"None"`: the law's own
    /// default, which the doc states (the matched gains, which depend on the model). Passing
    /// this value is the same as passing nothing (tested for every law).
    pub default: &'static str,
    /// What it is, its rule and its default, in plain words.
    pub doc: &'static str,
}

impl Param {
    /// The value of a choice given by its name `s` (Python's `sign_mode="hysteresis"`).
    ///
    /// # Errors
    /// [`Rule::NotOneOf`] if `s` is not one of the choices, [`Rule::WrongKind`] if the
    /// parameter is not a choice.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{ControlLaw, Gsmc, Value};
    /// let mode = Gsmc::<f64>::PARAMS.iter().find(|p| p.name == "sign_mode").unwrap();
    /// assert_eq!(mode.text::<f64>("hysteresis"), Ok(Value::Text("hysteresis")));
    /// assert_eq!(mode.text::<f64>("None").unwrap_err().to_string(), "sign_mode: must be one of 'none', 'memoryless', 'hysteresis'");
    /// ```
    pub fn text<T: RealField + Copy>(&self, s: &str) -> Result<Value<T>, ParamError> {
        let Kind::Choice(choices) = self.kind else {
            return Err(ParamError::new(self.name, Rule::WrongKind));
        };
        choices
            .iter()
            .find(|c| **c == s)
            .map(|c| Value::Text(c))
            .ok_or(ParamError::new(self.name, Rule::NotOneOf(choices)))
    }

    /// The value of a choice given by its index among the choices (the C API's `int32_t`).
    ///
    /// # Errors
    /// As [`Param::text`], for an index that is not one of a choice.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{ControlLaw, Gsmc, Value};
    /// let mode = Gsmc::<f64>::PARAMS.iter().find(|p| p.name == "sign_mode").unwrap();
    /// assert_eq!(mode.index::<f64>(1), Ok(Value::Text("memoryless")));
    /// assert!(mode.index::<f64>(3).is_err());
    /// ```
    pub fn index<T: RealField + Copy>(&self, i: i32) -> Result<Value<T>, ParamError> {
        let Kind::Choice(choices) = self.kind else {
            return Err(ParamError::new(self.name, Rule::WrongKind));
        };
        usize::try_from(i)
            .ok()
            .and_then(|i| choices.get(i))
            .map(|c| Value::Text(c))
            .ok_or(ParamError::new(self.name, Rule::NotOneOf(choices)))
    }
}

/// What a law is, for the generated APIs: [`AnyController::LAWS`](super::AnyController::LAWS)
/// holds one per law of the registry.
///
/// # Examples
/// ```
/// let mrp = geosmc::AnyController::<f64>::LAWS.iter().find(|l| l.class == "MRPFeedback").unwrap();
/// assert_eq!(mrp.params.iter().map(|p| p.name).collect::<Vec<_>>(), ["K", "P", "Ki", "integral_limit", "gyroscopic", "known_torque"]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LawInfo {
    /// The registry name (`"gsmc"`).
    pub name: &'static str,
    /// The class name in Python (`"GSMC"`).
    pub class: &'static str,
    /// The label for plots and tables.
    pub label: &'static str,
    /// What the law is and computes, with its source.
    pub summary: &'static str,
    /// Its constructor parameters after `inertia`, in constructor order.
    pub params: &'static [Param],
}

/// The named values given to a law's constructor ([`ControlLaw::from_params`]): each
/// parameter of [`ControlLaw::PARAMS`] at most once; an absent one takes the law's default.
/// The accessors check the kind, so the law's code only states its defaults and rules.
///
/// [`ControlLaw::PARAMS`]: super::ControlLaw::PARAMS
/// [`ControlLaw::from_params`]: super::ControlLaw::from_params
///
/// # Examples
/// ```
/// use geosmc::controllers::params::Args;
/// use geosmc::Value;
/// use nalgebra::Matrix4;
/// let given = [
///     ("lam", Some(Value::Scalar(0.2))),
///     ("k_r", Some(Value::Scalar(2.0))),
///     ("k_s", Some(Value::Matrix4(Matrix4::identity()))),
///     ("m0", None),
/// ];
/// let args = Args::new(&given);
/// assert_eq!(args.real("lam"), Ok(Some(0.2)));
/// assert_eq!(args.real("m0"), Ok(None)); // absent: the law's default
/// assert_eq!(args.matrix4("k_r")?, Some(Matrix4::identity() * 2.0)); // a scalar k is k I4
/// assert_eq!(args.matrix3("k_s").unwrap_err().to_string(), "k_s: has the wrong kind (scalar, vector or matrix)");
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Args<'a, T: RealField + Copy> {
    given: &'a [(&'static str, Option<Value<T>>)],
}

impl<'a, T: RealField + Copy> Args<'a, T> {
    /// The values `given`, by name; `None` is an absent value.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// let given = [("k_p", Some(geosmc::Value::Scalar(2.0)))];
    /// assert_eq!(Args::new(&given).real("k_p"), Ok(Some(2.0)));
    /// ```
    #[must_use]
    pub const fn new(given: &'a [(&'static str, Option<Value<T>>)]) -> Self {
        Self { given }
    }

    /// No value: every parameter takes its default.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// assert_eq!(Args::<f64>::none().real("lam"), Ok(None));
    /// ```
    #[must_use]
    pub const fn none() -> Self {
        Self { given: &[] }
    }

    /// Every given name is one of `params`.
    ///
    /// # Errors
    /// [`Rule::Unknown`] naming the first name that is not.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::controllers::QuaternionPd;
    /// use geosmc::{ControlLaw, Value};
    /// let given = [("k_i", Some(Value::Scalar(1.0)))];
    /// let e = Args::new(&given).check(QuaternionPd::<f64>::PARAMS).unwrap_err();
    /// assert_eq!(e.to_string(), "k_i: is not known to this controller");
    /// ```
    pub fn check(&self, params: &[Param]) -> Result<(), ParamError> {
        for (name, _) in self.given {
            if !params.iter().any(|p| p.name == *name) {
                return Err(ParamError::new(name, Rule::Unknown));
            }
        }
        Ok(())
    }

    /// The value `name`, if given, whatever its kind ([`Field::with_value`] checks it).
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::Value;
    /// let given = [("k_p", Some(Value::Scalar(2.0))), ("k_d", None)];
    /// assert_eq!(Args::new(&given).value("k_p"), Some(Value::Scalar(2.0)));
    /// assert_eq!(Args::new(&given).value("k_d"), None); // absent: the default
    /// ```
    #[must_use]
    pub fn value(&self, name: &str) -> Option<Value<T>> {
        self.get(name).map(|(_, v)| v)
    }

    fn get(&self, name: &str) -> Option<(&'static str, Value<T>)> {
        self.given
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(n, v)| v.map(|v| (*n, v)))
    }

    /// The real number `name`, if given.
    ///
    /// # Errors
    /// [`Rule::WrongKind`] for a value that is not a scalar.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::Value;
    /// let given = [("k_p", Some(Value::Text("fast")))];
    /// assert!(Args::<f64>::new(&given).real("k_p").is_err());
    /// ```
    pub fn real(&self, name: &str) -> Result<Option<T>, ParamError> {
        match self.get(name) {
            None => Ok(None),
            Some((_, Value::Scalar(x))) => Ok(Some(x)),
            Some((n, _)) => Err(ParamError::new(n, Rule::WrongKind)),
        }
    }

    /// The 3-vector `name`, if given.
    ///
    /// # Errors
    /// [`Rule::WrongKind`] for a value that is not a 3-vector.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::Value;
    /// use nalgebra::Vector3;
    /// let given = [("known_torque", Some(Value::Vector3(Vector3::x())))];
    /// assert_eq!(Args::<f64>::new(&given).vector3("known_torque"), Ok(Some(Vector3::x())));
    /// ```
    pub fn vector3(&self, name: &str) -> Result<Option<Vector3<T>>, ParamError> {
        match self.get(name) {
            None => Ok(None),
            Some((_, Value::Vector3(v))) => Ok(Some(v)),
            Some((n, _)) => Err(ParamError::new(n, Rule::WrongKind)),
        }
    }

    /// The 3×3 gain `name`, if given (a scalar `k` is `k I3`).
    ///
    /// # Errors
    /// [`Rule::WrongKind`] for a value that is neither a scalar nor a 3×3 matrix.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::Value;
    /// use nalgebra::Matrix3;
    /// let given = [("k_d", Some(Value::Scalar(2.0)))];
    /// assert_eq!(Args::new(&given).matrix3("k_d"), Ok(Some(Matrix3::identity() * 2.0)));
    /// ```
    pub fn matrix3(&self, name: &str) -> Result<Option<Matrix3<T>>, ParamError> {
        match self.get(name) {
            None => Ok(None),
            Some((_, Value::Scalar(k))) => Ok(Some(Matrix3::identity() * k)),
            Some((_, Value::Matrix3(m))) => Ok(Some(m)),
            Some((n, _)) => Err(ParamError::new(n, Rule::WrongKind)),
        }
    }

    /// The 4×4 gain `name`, if given (a scalar `k` is `k I4`).
    ///
    /// # Errors
    /// [`Rule::WrongKind`] for a value that is neither a scalar nor a 4×4 matrix.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::Value;
    /// use nalgebra::{Matrix3, Matrix4};
    /// let given = [("k_r", Some(Value::Matrix3(Matrix3::identity())))];
    /// assert!(Args::<f64>::new(&given).matrix4("k_r").is_err()); // a 3×3 for a 4×4 gain
    /// ```
    pub fn matrix4(&self, name: &str) -> Result<Option<Matrix4<T>>, ParamError> {
        match self.get(name) {
            None => Ok(None),
            Some((_, Value::Scalar(k))) => Ok(Some(Matrix4::identity() * k)),
            Some((_, Value::Matrix4(m))) => Ok(Some(m)),
            Some((n, _)) => Err(ParamError::new(n, Rule::WrongKind)),
        }
    }

    /// The choice `name`, if given ([`Param::text`], [`Param::index`] make the value).
    ///
    /// # Errors
    /// [`Rule::WrongKind`] for a value that is not a name.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::params::Args;
    /// use geosmc::Value;
    /// let given = [("sign_mode", Some(Value::Text("memoryless")))];
    /// assert_eq!(Args::<f64>::new(&given).text("sign_mode"), Ok(Some("memoryless")));
    /// ```
    pub fn text(&self, name: &str) -> Result<Option<&'static str>, ParamError> {
        match self.get(name) {
            None => Ok(None),
            Some((_, Value::Text(s))) => Ok(Some(s)),
            Some((n, _)) => Err(ParamError::new(n, Rule::WrongKind)),
        }
    }
}

/// What a law's parameter or state field is in the API: the [`Kind`] its type implies, its
/// [`Value`], and the field with a given value. `#[derive(Law)]` reads and reports every
/// declared field through this, so a law writes no argument reading of its own.
///
/// # Examples
/// ```
/// use geosmc::controllers::params::{Field, Kind};
/// use geosmc::Value;
/// use nalgebra::Matrix3;
/// assert_eq!(<Matrix3<f64> as Field<f64>>::KIND, Kind::Gain3);
/// let k = Matrix3::<f64>::zeros().with_value(Value::Scalar(2.0), "k_d")?;
/// assert_eq!(k, Matrix3::identity() * 2.0); // a scalar k is k I3
/// assert!(1.0_f64.with_value(Value::Text("fast"), "k_p").is_err());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait Field<T: RealField + Copy>: Sized {
    /// The kind of value the field takes.
    const KIND: Kind;
    /// The field as a value; `None` for an optional field that is absent.
    fn value(&self) -> Option<Value<T>>;
    /// The field with the value `value` given for the parameter `name` (`self` is the
    /// default, which a model keeps its inertia from).
    ///
    /// # Errors
    /// [`Rule::WrongKind`] for a value of another kind; the field's own rule where it has
    /// one (a model's `m0`, a choice's names).
    fn with_value(&self, value: Value<T>, name: &'static str) -> Result<Self, ParamError>;
}

fn wrong<X>(name: &'static str) -> Result<X, ParamError> {
    Err(ParamError::new(name, Rule::WrongKind))
}

impl<T: RealField + Copy> Field<T> for T {
    const KIND: Kind = Kind::Real;

    fn value(&self) -> Option<Value<T>> {
        Some(Value::Scalar(*self))
    }

    fn with_value(&self, value: Value<T>, name: &'static str) -> Result<Self, ParamError> {
        match value {
            Value::Scalar(x) => Ok(x),
            _ => wrong(name),
        }
    }
}

impl<T: RealField + Copy> Field<T> for Option<T> {
    const KIND: Kind = Kind::Optional;

    fn value(&self) -> Option<Value<T>> {
        self.map(Value::Scalar)
    }

    fn with_value(&self, value: Value<T>, name: &'static str) -> Result<Self, ParamError> {
        match value {
            Value::Scalar(x) => Ok(Some(x)),
            _ => wrong(name),
        }
    }
}

impl<T: RealField + Copy> Field<T> for Vector3<T> {
    const KIND: Kind = Kind::Vector3;

    fn value(&self) -> Option<Value<T>> {
        Some(Value::Vector3(*self))
    }

    fn with_value(&self, value: Value<T>, name: &'static str) -> Result<Self, ParamError> {
        match value {
            Value::Vector3(v) => Ok(v),
            _ => wrong(name),
        }
    }
}

impl<T: RealField + Copy> Field<T> for Matrix3<T> {
    const KIND: Kind = Kind::Gain3;

    fn value(&self) -> Option<Value<T>> {
        Some(Value::Matrix3(*self))
    }

    fn with_value(&self, value: Value<T>, name: &'static str) -> Result<Self, ParamError> {
        match value {
            Value::Scalar(k) => Ok(Matrix3::identity() * k),
            Value::Matrix3(m) => Ok(m),
            _ => wrong(name),
        }
    }
}

impl<T: RealField + Copy> Field<T> for Matrix4<T> {
    const KIND: Kind = Kind::Gain4;

    fn value(&self) -> Option<Value<T>> {
        Some(Value::Matrix4(*self))
    }

    fn with_value(&self, value: Value<T>, name: &'static str) -> Result<Self, ParamError> {
        match value {
            Value::Scalar(k) => Ok(Matrix4::identity() * k),
            Value::Matrix4(m) => Ok(m),
            _ => wrong(name),
        }
    }
}

/// One of a fixed set of names, as a parameter ([`Kind::Choice`]): a mode of a law.
///
/// # Examples
/// ```
/// use geosmc::controllers::params::{Choice, Field, Kind};
/// use geosmc::SignMode;
/// assert_eq!(<SignMode as Choice>::from_name("memoryless"), Some(SignMode::Memoryless));
/// assert_eq!(<SignMode as Field<f64>>::KIND, Kind::Choice(&["none", "memoryless", "hysteresis"]));
/// ```
pub trait Choice: Copy + 'static {
    /// The names, in the order of the C API's indices.
    const NAMES: &'static [&'static str];
    /// The choice's name.
    fn name(self) -> &'static str;
    /// The choice called `name`, if there is one.
    fn from_name(name: &str) -> Option<Self>;
}

/// [`Field`] for a [`Choice`]: `choice_field!(SignMode)`.
macro_rules! choice_field {
    ($choice:ty) => {
        impl<T: nalgebra::RealField + Copy> $crate::controllers::params::Field<T> for $choice {
            const KIND: $crate::controllers::params::Kind =
                $crate::controllers::params::Kind::Choice(
                    <$choice as $crate::controllers::params::Choice>::NAMES,
                );

            fn value(&self) -> Option<$crate::controllers::Value<T>> {
                Some($crate::controllers::Value::Text(
                    $crate::controllers::params::Choice::name(*self),
                ))
            }

            fn with_value(
                &self,
                value: $crate::controllers::Value<T>,
                name: &'static str,
            ) -> Result<Self, $crate::error::ParamError> {
                $crate::controllers::params::choice(value, name)
            }
        }
    };
}

/// The choice a value names ([`Field::with_value`] of a [`Choice`]).
///
/// # Errors
/// [`Rule::NotOneOf`] for a name that is not one of the choices, [`Rule::WrongKind`] for a
/// value that is not a name.
///
/// # Examples
/// ```
/// use geosmc::controllers::params::choice;
/// use geosmc::{SignMode, Value};
/// assert_eq!(choice::<f64, SignMode>(Value::Text("hysteresis"), "sign_mode"), Ok(SignMode::Hysteresis));
/// let e = choice::<f64, SignMode>(Value::Text("auto"), "sign_mode").unwrap_err();
/// assert_eq!(e.to_string(), "sign_mode: must be one of 'none', 'memoryless', 'hysteresis'");
/// ```
pub fn choice<T: RealField + Copy, C: Choice>(
    value: Value<T>,
    name: &'static str,
) -> Result<C, ParamError> {
    match value {
        Value::Text(s) => C::from_name(s).ok_or(ParamError::new(name, Rule::NotOneOf(C::NAMES))),
        _ => wrong(name),
    }
}

/// The value of a state variable that may be unset (MRP feedback's time of the previous
/// command): NaN is "unset", anything else must be finite.
///
/// # Errors
/// [`Rule::WrongKind`] for a value that is not a scalar; [`Rule::NotFinite`] for ±∞.
///
/// # Examples
/// ```
/// use geosmc::controllers::params::optional_state;
/// use geosmc::Value;
/// assert_eq!(optional_state(Value::Scalar(f64::NAN), "t_prev"), Ok(None));
/// assert_eq!(optional_state(Value::Scalar(2.0), "t_prev"), Ok(Some(2.0)));
/// assert!(optional_state(Value::Scalar(f64::INFINITY), "t_prev").is_err());
/// ```
pub fn optional_state<T: RealField + Copy>(
    value: Value<T>,
    name: &'static str,
) -> Result<Option<T>, ParamError> {
    match value {
        // NaN (`t != t`) is "unset".
        #[allow(clippy::eq_op)]
        Value::Scalar(t) if t != t => Ok(None),
        Value::Scalar(t) => finite(t, name).map(Some),
        _ => wrong(name),
    }
}

/// What holds a law's model `M̂` (its `#[law(model)]` field): the [`Inertia`] itself, or a
/// model built on it ([`Lagrangian`](crate::Lagrangian)).
///
/// # Examples
/// ```
/// use geosmc::controllers::params::Model;
/// use geosmc::{Inertia, Lagrangian};
/// let m = Inertia::new(nalgebra::Matrix3::<f64>::identity() * 6.0)?;
/// let model = Lagrangian::new(m, 6.0)?;
/// let smaller = Model::with_inertia(&model, m.scaled(0.5)?);
/// assert_eq!((smaller.inertia().lambda_max(), smaller.m0()), (3.0, 3.0)); // m0 clamped
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait Model<T: RealField + Copy> {
    /// `M̂`.
    fn inertia(&self) -> &Inertia<T>;
    /// The same model on another `M̂`.
    #[must_use]
    fn with_inertia(&self, inertia: Inertia<T>) -> Self;
}

impl<T: RealField + Copy> Model<T> for Inertia<T> {
    fn inertia(&self) -> &Inertia<T> {
        self
    }

    fn with_inertia(&self, inertia: Inertia<T>) -> Self {
        inertia
    }
}
