//! Input checks shared by the batch functions: shapes and finiteness, with the argument's name and
//! the first bad index in every message.

use crate::error::{format_index, Error, Result};

/// Formats a shape as `(3, 4)`.
pub fn format_shape(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// A shape error for `arg`.
pub fn shape_error(arg: &'static str, expected: &str, shape: &[usize]) -> Error {
    Error::Shape {
        arg,
        expected: expected.to_string(),
        got: format_shape(shape),
    }
}

/// Fails on the first NaN or infinity of the row-major array `data` of shape `shape`.
pub fn check_finite(arg: &'static str, data: &[f64], shape: &[usize]) -> Result<()> {
    match data.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(flat) => Err(Error::NonFinite {
            arg,
            index: format_index(&unravel(flat, shape)),
            value: data[flat],
        }),
    }
}

/// The multi-index of flat position `flat` in a row-major array of shape `shape`.
pub fn unravel(mut flat: usize, shape: &[usize]) -> Vec<usize> {
    let mut index = vec![0; shape.len()];
    for (slot, &extent) in index.iter_mut().zip(shape).rev() {
        *slot = flat % extent.max(1);
        flat /= extent.max(1);
    }
    index
}

/// Checks a thread count: `None` means all cores, otherwise at least one.
pub fn check_threads(threads: Option<i64>) -> Result<Option<usize>> {
    match threads {
        None => Ok(None),
        Some(k) if k >= 1 => usize::try_from(k).map(Some).map_err(|_| bad_threads(k)),
        Some(k) => Err(bad_threads(k)),
    }
}

fn bad_threads(k: i64) -> Error {
    Error::BadOption {
        arg: "threads",
        allowed: "None or an integer >= 1",
        got: k.to_string(),
    }
}
