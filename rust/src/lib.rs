//! planarik: exact, iteration-free geometric inverse kinematics and motion planning for
//! redundant planar manipulators.
//!
//! The pure core ([`chain`], [`sweep`], [`manipulability`], [`batch`]) knows nothing of Python;
//! the binding in `python.rs` (feature `python`) only converts arrays and errors.

pub mod batch;
pub mod chain;
pub mod error;
pub mod fastmath;
pub mod geometry;
pub mod lanes;
pub mod manipulability;
pub mod parallel;
pub mod plan;
pub mod poses;
pub mod shapes;
pub mod single;
pub mod solver;
pub mod sweep;
pub mod validate;

#[cfg(feature = "python")]
mod python;

pub use chain::{Chain, Vec2};
pub use error::{Error, Result};
