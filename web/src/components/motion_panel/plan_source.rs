//! The plan the panel rolls out: one cbs_output.yaml, or several taken as stages in file-name
//! order (`cbs_output_1_fetch.yaml`, `cbs_output_rrt_2.yaml`), joined as the lab's script
//! and `planlab simulate` join them, with any `holds:` they carry.

use crate::browser::TextFile;
use planlab::io;
use planlab::plan::Plan;
use planlab::robot::fix::holds_from_yaml;
use planlab::robot::rollout::{join_stages, Hold};
use std::rc::Rc;

#[derive(Clone, Debug, PartialEq)]
pub struct LoadedPlan {
    /// File names, for the panel's heading.
    pub source: String,
    /// The files' plans, in order.
    pub given: Vec<Plan>,
    pub joined: Rc<Plan>,
    /// Holds written into the files (by `simulate --fix -o`).
    pub holds: Vec<Hold>,
}

/// Reads the files; the error names the file and the place in it.
pub fn load(files: &[TextFile]) -> Result<LoadedPlan, String> {
    let mut files: Vec<&TextFile> = files.iter().collect();
    files.sort_by(|a, b| a.name.cmp(&b.name));
    let mut given = Vec::new();
    let mut holds = Vec::new();
    for f in &files {
        given.push(io::read_plan(&f.text).map_err(|e| format!("{}: {e}", f.name))?);
        holds.extend(holds_from_yaml(&f.text).map_err(|e| format!("{}: {e}", f.name))?);
    }
    let joined = join_stages(&given).map_err(|e| e.to_string())?;
    Ok(LoadedPlan {
        source: files
            .iter()
            .map(|f| f.name.as_str())
            .collect::<Vec<_>>()
            .join(" + "),
        given,
        joined: Rc::new(joined),
        holds,
    })
}
