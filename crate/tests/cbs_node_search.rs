//! Re-running a constraint-tree node's low-level search (`Cbs::node_search`) finds the path
//! that node holds for the robot it replanned.

use planlab::grid::{Cell, Grid};
use planlab::scenario::{Agent, Scenario};
use planlab::search::cbs::{Cbs, CbsOptions};
use planlab::search::distance::SearchInstance;
use planlab::search::outcome::Outcome;
use planlab::stepper::{Step, Stepper};
use std::rc::Rc;

/// Four robots crossing an open 5×5 grid to the opposite sides: plenty of conflicts.
fn crossing() -> Scenario {
    let grid = Grid::new(5, 5).unwrap();
    let agents = vec![
        Agent::new(0, Cell::new(0, 2), Cell::new(4, 2)),
        Agent::new(1, Cell::new(4, 2), Cell::new(0, 2)),
        Agent::new(2, Cell::new(2, 0), Cell::new(2, 4)),
        Agent::new(3, Cell::new(2, 4), Cell::new(2, 0)),
    ];
    Scenario::new(grid, agents)
}

#[test]
fn each_nodes_search_reproduces_its_replanned_path() {
    let instance = Rc::new(SearchInstance::new(&crossing()).unwrap());
    // Without bypassing, a node's paths stay the ones it was made with.
    let options = CbsOptions {
        bypass: false,
        ..CbsOptions::default()
    };
    let mut cbs = Cbs::new(instance, options);
    assert!(matches!(cbs.run_to_end(), Outcome::Solved(_)));
    assert!(
        cbs.node_count() > 1,
        "the instance has conflicts to split on"
    );
    assert!(
        cbs.node_search(0).is_none(),
        "the root replanned no single robot"
    );
    for id in 1..cbs.node_count() as u32 {
        let (agent, mut search) = cbs.node_search(id).unwrap();
        let mut expanded = 0;
        let path = loop {
            match search.step() {
                Step::Working(_) => expanded += 1,
                Step::Finished(path) => break path,
            }
        };
        assert!(expanded > 0);
        let held = &cbs.node_paths(id).unwrap()[agent];
        assert_eq!(path.as_ref(), Some(held), "node {id}, robot {agent}");
    }
    assert!(cbs.node_search(cbs.node_count() as u32).is_none());
}
