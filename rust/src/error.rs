//! The one error type of the core. Each variant names the argument and the first bad index, so
//! the binding can turn it into a Python exception without re-deriving anything.

use thiserror::Error;

/// Why a call was refused. Raised before any work starts; never a panic.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// An array has the wrong number of dimensions or the wrong size along one of them.
    #[error("{arg}: expected shape {expected}, got {got}")]
    Shape {
        /// The argument's name, as the user wrote it.
        arg: &'static str,
        /// The expected shape, e.g. `(B, 2)`.
        expected: String,
        /// The shape that came in, e.g. `(3, 4)`.
        got: String,
    },
    /// An entry is NaN or infinite.
    #[error("{arg}: entry {index} is {value}; every entry must be finite")]
    NonFinite {
        /// The argument's name.
        arg: &'static str,
        /// The first bad entry's multi-index, e.g. `[723, 0]`.
        index: String,
        /// The bad value, printed.
        value: f64,
    },
    /// A link length is zero or negative.
    #[error("lengths: entry [{index}] is {}; every link length must be > 0", readable(*value))]
    NonPositiveLength {
        /// The first bad link.
        index: usize,
        /// Its length.
        value: f64,
    },
    /// Fewer than two links.
    #[error("lengths: expected at least 2 links, got {n}")]
    TooFewLinks {
        /// The number of links given.
        n: usize,
    },
    /// An option string that is not one of the allowed values, or a bad thread count.
    #[error("{arg}: expected {allowed}, got {got}")]
    BadOption {
        /// The option's name.
        arg: &'static str,
        /// The allowed values, printed.
        allowed: &'static str,
        /// What came in, printed.
        got: String,
    },
    /// A target outside the workspace under the `raise` policy.
    #[error(
        "{arg}: {}distance {} from the base is outside the workspace annulus [{}, {}]",
        if index.is_empty() { String::new() } else { format!("entry {index} at ") },
        readable(*distance), readable(*inner), readable(*outer)
    )]
    Unreachable {
        /// The argument holding the target.
        arg: &'static str,
        /// Its multi-index, e.g. `[3]` or `[0, 7]`; empty for a single target.
        index: String,
        /// `|t|`.
        distance: f64,
        /// The inner radius `r_n` of the workspace.
        inner: f64,
        /// The outer radius `R_n` of the workspace.
        outer: f64,
    },
    /// An objective field that is out of range or of the wrong shape.
    #[error("objective.{field}: {message}")]
    BadObjective {
        /// The field's name, e.g. `rest_weight`.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A joint limit that is NaN, the wrong way round or too wide.
    #[error("limits: entry {index} is {}; {reason}", readable(*value))]
    BadLimits {
        /// The entry's index, e.g. `[2, 1]`.
        index: String,
        /// Its value.
        value: f64,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The link lengths add up to more than a double holds.
    #[error("lengths: the total reach overflows a 64-bit float")]
    ReachOverflow,
    /// A worker thread pool could not be built.
    #[error("threads: could not start a pool of {0}")]
    ThreadPool(String),
    /// The caller asked the job to stop (a Ctrl-C); its partial results are discarded.
    #[error("interrupted")]
    Interrupted,
}

impl Error {
    /// The same error, about argument `to` where it named `from`: for an API that takes one
    /// path (`path`) where the batch function takes many (`paths`).
    pub fn renamed(self, from: &str, to: &'static str) -> Self {
        let rename = |arg: &'static str| if arg == from { to } else { arg };
        match self {
            Error::Shape { arg, expected, got } => Error::Shape {
                arg: rename(arg),
                expected,
                got,
            },
            Error::NonFinite { arg, index, value } => Error::NonFinite {
                arg: rename(arg),
                index,
                value,
            },
            Error::Unreachable {
                arg,
                index,
                distance,
                inner,
                outer,
            } => Error::Unreachable {
                arg: rename(arg),
                index,
                distance,
                inner,
                outer,
            },
            other => other,
        }
    }
}

/// Result with the core's error.
pub type Result<T> = std::result::Result<T, Error>;

/// `x` printed briefly: Rust prints 1e200 with all its 201 digits unless asked for `{:e}`.
pub(crate) fn readable(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Formats a multi-index as `[i, j]`.
pub(crate) fn format_index(index: &[usize]) -> String {
    let parts: Vec<String> = index.iter().map(ToString::to_string).collect();
    format!("[{}]", parts.join(", "))
}
