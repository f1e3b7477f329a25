//! Status codes and the constructors' error report.

use core::ffi::c_char;
use core::fmt::{self, Write};

use geosmc::{ParamError, Rule};

/// What a call did: `GEOSMC_STATUS_OK`, or why it refused. The codes from
/// `GEOSMC_STATUS_NOT_FINITE` on are the core's rules (`geosmc::error::Rule`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GeosmcStatus {
    /// Done.
    Ok = 0,
    /// A required pointer is `NULL`.
    NullPointer = 1,
    /// The object was not initialized by a successful `_init` call.
    NotInitialized = 2,
    /// The controller's torque is not finite (its gains or model overflow the precision).
    TorqueNotFinite = 3,
    /// The state became non-finite in a step (`dt` too large for the dynamics).
    StateNotFinite = 4,
    /// A value is NaN or infinite.
    NotFinite = 10,
    /// A quaternion is zero.
    ZeroQuaternion = 11,
    /// A matrix that must be symmetric is not.
    NotSymmetric = 12,
    /// A matrix that must be positive definite is not.
    NotPositiveDefinite = 13,
    /// `m0` is outside `[λmin(M), λmax(M)]` (lem2).
    M0OutOfRange = 14,
    /// A scalar that must be positive is not.
    NotPositive = 15,
    /// A scalar that must be non-negative is negative.
    Negative = 16,
    /// A scalar that must lie in (0, 1) does not.
    NotInOpenUnitInterval = 17,
    /// A scalar that must lie in [0, 1) does not.
    NotInUnitInterval = 18,
    /// A sign that must be +1 or −1 is not.
    NotASign = 19,
    /// A count that must be at least 1 is 0.
    Zero = 20,
    /// Too many steps.
    TooManySteps = 21,
    /// A name that is not known (a controller that is not in the registry).
    Unknown = 22,
    /// A value of the wrong kind.
    WrongKind = 23,
    /// A choice that is not one of the allowed ones (a sign mode).
    NotOneOf = 24,
    /// A matrix that must be a rotation is not.
    NotARotation = 25,
    /// An inertia whose principal moments break the triangle inequality.
    NotARigidBody = 26,
    /// A matrix so small that its inverse overflows.
    InverseOverflows = 27,
    /// A duration that is not a whole number of steps.
    NotAMultipleOfDt = 28,
    /// Per-lane arguments of a batch without one entry per lane (the core's batch engine;
    /// no C function returns it).
    NotOnePerLane = 29,
    /// A parameter given without the one it refines (an integral limit without integral
    /// action).
    OnlyWith = 30,
    /// A value that rounds to 0 or to infinity in a lower precision (the core's float32
    /// study; no C function returns it).
    Rounds = 31,
    /// A vector that must give a direction is zero (the core's reaction wheels; no C
    /// function returns it yet).
    ZeroVector = 32,
    /// More entries than fixed storage holds (the core's reaction wheels).
    TooMany = 33,
    /// Wheels whose spin inertia the body's inertia cannot hold (the core's reaction wheels).
    ExceedsBody = 34,
    /// An index that does not name one of the wheels (the core's reaction wheels).
    NoSuchWheel = 35,
    /// A sensor's latency longer than its period (the core's flight sensors; no C function
    /// returns it).
    LongerThanPeriod = 36,
    /// A time window whose end is not after its start (the core's star-tracker outages; no
    /// C function returns it).
    EmptyWindow = 37,
    /// A standard deviation whose square overflows (the MEKF's σ).
    SquareOverflows = 38,
}

impl GeosmcStatus {
    /// Every status, for the lookup from a C `int`.
    const ALL: [Self; 34] = [
        Self::Ok,
        Self::NullPointer,
        Self::NotInitialized,
        Self::TorqueNotFinite,
        Self::StateNotFinite,
        Self::NotFinite,
        Self::ZeroQuaternion,
        Self::NotSymmetric,
        Self::NotPositiveDefinite,
        Self::M0OutOfRange,
        Self::NotPositive,
        Self::Negative,
        Self::NotInOpenUnitInterval,
        Self::NotInUnitInterval,
        Self::NotASign,
        Self::Zero,
        Self::TooManySteps,
        Self::Unknown,
        Self::WrongKind,
        Self::NotOneOf,
        Self::NotARotation,
        Self::NotARigidBody,
        Self::InverseOverflows,
        Self::NotAMultipleOfDt,
        Self::NotOnePerLane,
        Self::OnlyWith,
        Self::Rounds,
        Self::ZeroVector,
        Self::TooMany,
        Self::ExceedsBody,
        Self::NoSuchWheel,
        Self::LongerThanPeriod,
        Self::EmptyWindow,
        Self::SquareOverflows,
    ];
}

impl From<Rule> for GeosmcStatus {
    fn from(rule: Rule) -> Self {
        match rule {
            Rule::NotFinite => Self::NotFinite,
            Rule::ZeroQuaternion => Self::ZeroQuaternion,
            Rule::NotSymmetric => Self::NotSymmetric,
            Rule::NotPositiveDefinite => Self::NotPositiveDefinite,
            Rule::M0OutOfRange { .. } => Self::M0OutOfRange,
            Rule::NotPositive => Self::NotPositive,
            Rule::Negative => Self::Negative,
            Rule::NotInOpenUnitInterval => Self::NotInOpenUnitInterval,
            Rule::NotInUnitInterval => Self::NotInUnitInterval,
            Rule::NotASign => Self::NotASign,
            Rule::Zero => Self::Zero,
            Rule::TooManySteps => Self::TooManySteps,
            Rule::Unknown => Self::Unknown,
            Rule::WrongKind => Self::WrongKind,
            Rule::NotOneOf(_) => Self::NotOneOf,
            Rule::NotARotation => Self::NotARotation,
            Rule::NotARigidBody { .. } => Self::NotARigidBody,
            Rule::InverseOverflows => Self::InverseOverflows,
            Rule::NotAMultipleOfDt { .. } => Self::NotAMultipleOfDt,
            Rule::NotOnePerLane { .. } => Self::NotOnePerLane,
            Rule::OnlyWith(_) => Self::OnlyWith,
            Rule::Rounds { .. } => Self::Rounds,
            Rule::ZeroVector => Self::ZeroVector,
            Rule::TooMany { .. } => Self::TooMany,
            Rule::ExceedsBody => Self::ExceedsBody,
            Rule::NoSuchWheel { .. } => Self::NoSuchWheel,
            Rule::LongerThanPeriod { .. } => Self::LongerThanPeriod,
            Rule::EmptyWindow => Self::EmptyWindow,
            Rule::SquareOverflows => Self::SquareOverflows,
        }
    }
}

/// A constructor's report of what it refused: the status, the parameter's name as in the
/// Python API (`"lam"`, `"k_r"`, `"inertia"`, …) and the core's message
/// (`"lam: must be positive, got -0.5"`), both NUL-terminated and truncated to fit.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct GeosmcError {
    /// The status the call returned.
    pub status: GeosmcStatus,
    /// The parameter that broke a rule; empty when no parameter is at fault.
    pub param: [c_char; 24],
    /// The message, as the Python `ValueError` says it.
    pub message: [c_char; 104],
}

/// Writes into a fixed C buffer, truncating, always leaving a NUL at the end.
struct CBuf<'a> {
    buf: &'a mut [c_char],
    len: usize,
}

impl Write for CBuf<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len + 1 >= self.buf.len() {
                break;
            }
            self.buf[self.len] = b as c_char;
            self.len += 1;
        }
        if let Some(end) = self.buf.get_mut(self.len) {
            *end = 0;
        }
        Ok(())
    }
}

fn fill(buf: &mut [c_char], args: fmt::Arguments<'_>) {
    buf.fill(0);
    let _ = CBuf { buf, len: 0 }.write_fmt(args);
}

/// Why a constructor refused, before it is written out as a [`GeosmcError`].
#[derive(Clone, Copy, Debug)]
pub(crate) enum Refusal {
    /// A core rule, from the core's checks.
    Rule(ParamError),
    /// An argument the C layer refused (a `NULL`, an unknown name or choice).
    Arg(GeosmcStatus, &'static str, &'static str),
}

impl From<ParamError> for Refusal {
    fn from(e: ParamError) -> Self {
        Self::Rule(e)
    }
}

impl GeosmcError {
    fn of(r: &Refusal) -> Self {
        let mut out = Self {
            status: GeosmcStatus::Ok,
            param: [0; 24],
            message: [0; 104],
        };
        match r {
            Refusal::Rule(e) => {
                out.status = GeosmcStatus::from(e.rule);
                fill(&mut out.param, format_args!("{}", e.param));
                if cfg!(feature = "value-messages") {
                    fill(&mut out.message, format_args!("{e}"));
                } else {
                    let rule = GeosmcStatus::from(e.rule).message().to_str().unwrap_or("");
                    fill(&mut out.message, format_args!("{}: {rule}", e.param));
                }
            }
            Refusal::Arg(status, param, message) => {
                out.status = *status;
                fill(&mut out.param, format_args!("{param}"));
                fill(&mut out.message, format_args!("{param}: {message}"));
            }
        }
        out
    }
}

/// A short, static, NUL-terminated description of the status with code `status`.
#[unsafe(no_mangle)]
pub extern "C" fn geosmc_status_message(status: i32) -> *const c_char {
    match GeosmcStatus::ALL.into_iter().find(|s| *s as i32 == status) {
        Some(s) => s.message().as_ptr(),
        None => c"not a geosmc status".as_ptr(),
    }
}

impl GeosmcStatus {
    fn message(self) -> &'static core::ffi::CStr {
        match self {
        Self::Ok => c"ok",
        Self::NullPointer => c"a required pointer is NULL",
        Self::NotInitialized => c"the object was not initialized",
        Self::TorqueNotFinite => c"the torque is not finite",
        Self::StateNotFinite => c"the state became non-finite (try a smaller dt)",
        Self::NotFinite => c"must be finite (no NaN or infinity)",
        Self::ZeroQuaternion => c"must be a nonzero quaternion",
        Self::NotSymmetric => c"must be symmetric",
        Self::NotPositiveDefinite => c"must be positive definite",
        Self::M0OutOfRange => c"must lie in [lambda_min(M), lambda_max(M)] (lem2)",
        Self::NotPositive => c"must be positive",
        Self::Negative => c"must be non-negative",
        Self::NotInOpenUnitInterval => c"must lie in (0, 1)",
        Self::NotInUnitInterval => c"must lie in [0, 1)",
        Self::NotASign => c"must be +1 or -1",
        Self::Zero => c"must be >= 1",
        Self::TooManySteps => c"gives too many steps",
        Self::Unknown => c"is not a known name",
        Self::WrongKind => c"is of the wrong kind",
        Self::NotOneOf => c"is not one of the allowed choices",
        Self::NotARotation => c"must be a rotation matrix",
        Self::NotARigidBody => {
            c"must be a rigid body's inertia (each principal moment at most the sum of the others)"
        }
        Self::InverseOverflows => c"is so small that its inverse overflows",
        Self::NotAMultipleOfDt => c"must be a whole number of steps dt",
        Self::NotOnePerLane => c"must hold one entry per lane",
        Self::OnlyWith => c"applies only with another parameter",
        Self::Rounds => c"rounds to 0 or to infinity in a lower precision",
        Self::ZeroVector => c"must be a nonzero vector",
        Self::TooMany => c"holds more entries than fit",
        Self::ExceedsBody => c"is more than the body's inertia holds",
        Self::NoSuchWheel => c"does not name a wheel",
        Self::LongerThanPeriod => c"must not exceed the sensor's period",
        Self::EmptyWindow => c"must end after it starts",
        Self::SquareOverflows => c"is so large that its square overflows",
        }
    }
}

/// Writes the outcome of a constructor to `err` if it is not `NULL`, and returns its status.
pub(crate) fn report(err: *mut GeosmcError, outcome: Result<(), Refusal>) -> GeosmcStatus {
    let e = match &outcome {
        Ok(()) => GeosmcError {
            status: GeosmcStatus::Ok,
            param: [0; 24],
            message: [0; 104],
        },
        Err(r) => GeosmcError::of(r),
    };
    if !err.is_null() {
        // SAFETY: the caller passes NULL or a pointer to a `GeosmcError` it owns.
        unsafe { err.write(e) };
    }
    e.status
}
