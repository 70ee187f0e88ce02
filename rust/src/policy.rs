//! The options of a call, parsed from their names: what to do with unreachable targets, how a
//! path is seeded, which angles manipulability differentiates by ([`Wrt`], the kernel's), and
//! how many threads to use.

use crate::error::{Error, Result};
use crate::kernel::Wrt;

/// What to do with a target outside the workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unreachable {
    /// Refuse the whole call, naming the first unreachable target.
    Raise,
    /// A row of NaN and status 2.
    Nan,
    /// Solve for the nearest workspace point, status 1.
    Clamp,
}

/// Which configuration each path point is solved from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seeding {
    /// Every point from the initial configuration (the paper's proposal).
    Initial,
    /// Each point from the previous point's solution (the Sheng et al. 2006 baseline).
    Previous,
    /// Several candidate poses per point, the least joint motion through certified
    /// transitions (`crate::graph`).
    Graph,
}

/// Parses `name` as one of `choices`, or fails naming the option `arg`.
fn parse<T: Copy>(
    arg: &'static str,
    allowed: &'static str,
    choices: &[(&str, T)],
    name: &str,
) -> Result<T> {
    choices
        .iter()
        .find(|(choice, _)| *choice == name)
        .map(|&(_, value)| value)
        .ok_or_else(|| Error::BadOption {
            arg,
            allowed,
            got: format!("{name:?}"),
        })
}

impl Unreachable {
    /// Parses `"raise"`, `"nan"` or `"clamp"`.
    pub fn parse(name: &str) -> Result<Self> {
        let choices = [
            ("raise", Self::Raise),
            ("nan", Self::Nan),
            ("clamp", Self::Clamp),
        ];
        parse("unreachable", "'raise', 'nan' or 'clamp'", &choices, name)
    }
}

impl Seeding {
    /// Parses `"initial"`, `"previous"` or `"graph"`.
    pub fn parse(name: &str) -> Result<Self> {
        let choices = [
            ("initial", Self::Initial),
            ("previous", Self::Previous),
            ("graph", Self::Graph),
        ];
        parse(
            "seeding",
            "'initial', 'previous' or 'graph'",
            &choices,
            name,
        )
    }
}

impl Wrt {
    /// Parses `"link"` or `"joint"`.
    pub fn parse(name: &str) -> Result<Self> {
        parse(
            "wrt",
            "'link' or 'joint'",
            &[("link", Self::Link), ("joint", Self::Joint)],
            name,
        )
    }
}

/// The most worker threads a call may ask for; the engine serves a count above the machine's
/// cores with the cores it has, so asking for more builds nothing more.
pub const MAX_THREADS: i64 = 1024;

/// The most starting poses a call may ask for.
pub const MAX_STARTS: i64 = 1024;

/// A count of starting poses as given: `1..=MAX_STARTS`.
pub fn starts(starts: i64) -> Result<usize> {
    match starts {
        1..=MAX_STARTS => Ok(starts as usize),
        _ => Err(Error::BadOption {
            arg: "starts",
            allowed: "an integer in 1..1024",
            got: starts.to_string(),
        }),
    }
}

/// A thread count as given: `None` for the default pool, otherwise `1..=MAX_THREADS`.
pub fn threads(threads: Option<i64>) -> Result<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(k @ 1..=MAX_THREADS) => Ok(Some(k as usize)),
        Some(k) => Err(Error::BadOption {
            arg: "threads",
            allowed: "None or an integer in 1..1024",
            got: k.to_string(),
        }),
    }
}
