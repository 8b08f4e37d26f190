//! planlab's browser playground: a yew front end over the planning core. The core's types are
//! the state; this crate draws them and turns clicks and keys into edits.

pub mod app;
pub mod browser;
pub mod components;
pub mod editor;
pub mod examples;
pub mod frame_budget;
pub mod frame_loop;
pub mod palette;
pub mod planner;
pub mod planner_worker;
pub mod playback;
pub mod scenario_files;
pub mod session;
pub mod startup;
pub mod tree_layout;
pub mod view_mode;
