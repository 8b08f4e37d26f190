//! The view, one component per file. Components get the slice of state they draw and a
//! callback to ask for a change; none of them owns scenario state.

pub mod comparator_panel;
pub mod continuous_cbs_panel;
pub mod ct_tree;
pub mod files_panel;
pub mod grid_view;
pub mod help_overlay;
pub mod legend;
pub mod marker;
pub mod motion_panel;
pub mod nmpc_panel;
pub mod planner_panel;
pub mod problems;
pub mod robot_list;
pub mod rrt_panel;
pub mod speed_panel;
pub mod stats;
pub mod timeline;
pub mod toolbar;
pub mod widgets;
