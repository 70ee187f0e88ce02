//! A solving call's options as read from Python, each checked once by the core's parsers:
//! how to treat an unreachable target, the objective and the scene (frozen values borrowed for
//! the call, each checked against the arm), the starts, and the threads.

use super::convert::{count, text, threads};
use super::objective::PyObjective;
use super::scene::PyScene;
use crate::objective::Objective;
use crate::policy::{self, Unreachable};
use crate::scene::Scene;
use crate::Error;
use pyo3::prelude::*;

/// The options every solving method takes: how to treat an unreachable target, the objective,
/// the starts, the scene, and the threads.
pub(super) struct Options<'o> {
    pub(super) policy: Unreachable,
    pub(super) objective: Option<&'o Objective>,
    pub(super) starts: usize,
    pub(super) scene: Option<&'o Scene>,
    pub(super) threads: Option<usize>,
}

/// An optional frozen value argument: None or a `T` (`allowed` names it in the refusal) that
/// `fits` the arm.
fn frozen_of<'o, T: pyo3::PyClass>(
    value: Option<&'o Bound<'_, PyAny>>,
    arg: &'static str,
    allowed: &'static str,
    fits: impl Fn(&T) -> crate::Result<()>,
) -> PyResult<Option<PyRef<'o, T>>> {
    let Some(value) = value.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    let cast = value.cast::<T>().map_err(|_| Error::BadOption {
        arg,
        allowed,
        got: value
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default(),
    })?;
    let borrowed = cast.borrow();
    fits(&borrowed)?;
    Ok(Some(borrowed))
}

/// The objective argument: None or a `planarik.Objective` (checked against the arm's links).
fn objective_of<'o>(
    value: Option<&'o Bound<'_, PyAny>>,
    n: usize,
) -> PyResult<Option<PyRef<'o, PyObjective>>> {
    let allowed = "a planarik.Objective or None";
    frozen_of(value, "objective", allowed, |o: &PyObjective| {
        o.0.check_links(n)
    })
}

/// The scene argument: None or a `planarik.Scene` (its link radii checked against the arm's).
fn scene_of<'o>(
    value: Option<&'o Bound<'_, PyAny>>,
    n: usize,
) -> PyResult<Option<PyRef<'o, PyScene>>> {
    let allowed = "a planarik.Scene or None";
    frozen_of(value, "scene", allowed, |s: &PyScene| s.0.check_links(n))
}

/// The frozen values a call's options borrow (its objective and scene, each checked against
/// the arm), held by the call while its options live.
pub(super) struct Frozen<'o> {
    objective: Option<PyRef<'o, PyObjective>>,
    scene: Option<PyRef<'o, PyScene>>,
}

impl<'o> Frozen<'o> {
    pub(super) fn of(
        objective: Option<&'o Bound<'_, PyAny>>,
        scene: Option<&'o Bound<'_, PyAny>>,
        n: usize,
    ) -> PyResult<Self> {
        Ok(Self {
            objective: objective_of(objective, n)?,
            scene: scene_of(scene, n)?,
        })
    }

    /// The options as read from Python, borrowing these values.
    pub(super) fn options(
        &self,
        unreachable: &Bound<'_, PyAny>,
        starts: &Bound<'_, PyAny>,
        threads_arg: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Options<'_>> {
        Ok(Options {
            policy: text(unreachable, Unreachable::parse)?,
            objective: self.objective.as_ref().map(|o| &o.0),
            starts: count(starts, policy::starts)?,
            scene: self.scene.as_ref().map(|s| &s.0),
            threads: threads(threads_arg)?,
        })
    }
}
