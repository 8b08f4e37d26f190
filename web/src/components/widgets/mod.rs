//! Small view pieces several panels share: they belong to no panel, so no panel imports
//! from another.

pub mod arena;
pub mod canvas;
pub mod slider;
