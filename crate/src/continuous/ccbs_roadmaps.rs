//! CCBS's roadmaps made a piece at a time: per robot, one block per stage from the stage's
//! planner (a grid block, or an RRT / RRT* tree grown [`SAMPLES_PER_PIECE`] samples per
//! piece), so that the page can spread the roadmaps over frames.

use super::ccbs::{CcbsSetup, LowLevelTotals};
use super::hybrid::StagePlanner;
use super::roadmap::{grid_block, tree_block, Block, Roadmap};
use super::task::StageFailure;
use super::tree::{derive_seed, StageSearch, TreeAlgo};
use super::TreeSnapshot;
use crate::grid::Cell;

/// A robot's roadmap being made, one piece per [`Ccbs::advance`].
pub(super) struct RoadmapBuild {
    pub(super) agent: usize,
    /// One per stage done so far.
    blocks: Vec<Block>,
    pub(super) trees: Vec<TreeSnapshot>,
    /// The tree of the next stage, while it grows.
    growing: Option<Box<StageSearch>>,
}

impl RoadmapBuild {
    pub(super) fn new(agent: usize) -> Self {
        RoadmapBuild {
            agent,
            blocks: Vec::new(),
            trees: Vec::new(),
            growing: None,
        }
    }

    /// One piece of robot `self.agent`'s roadmap (one block per stage from its planner): a
    /// grid block, or [`SAMPLES_PER_PIECE`] samples of a stage's tree; the roadmap once
    /// every block is made.
    pub(super) fn build_piece(
        &mut self,
        s: &CcbsSetup,
        totals: &mut LowLevelTotals,
    ) -> Result<Option<Roadmap>, StageFailure> {
        let (agent, k) = (self.agent, self.blocks.len());
        let stops = &s.stops[agent];
        if k + 1 == stops.len() {
            return finish_roadmap(&self.blocks, stops, s.speed).map(Some);
        }
        let (from, to) = (stops[k], stops[k + 1]);
        let unreachable = |samples, nodes| StageFailure {
            stage: k,
            from,
            to,
            samples,
            nodes,
        };
        let algo = match s.planners[agent][k] {
            StagePlanner::GridAStar => {
                let block = grid_block(&s.ws, cell_of(from), cell_of(to), s.grid_moves)
                    .ok_or(unreachable(0, 0))?;
                self.blocks.push(block);
                return Ok(None);
            }
            StagePlanner::Rrt => TreeAlgo::Rrt,
            StagePlanner::RrtStar => TreeAlgo::RrtStar,
        };
        let stage = self.growing.get_or_insert_with(|| {
            // The seeds of planning each robot alone (`rrt`, `rrt-star`).
            let seed = derive_seed(derive_seed(s.seed, &[agent as u64, 0]), &[k as u64]);
            Box::new(StageSearch::new(
                s.ws.clone(),
                algo,
                s.tree_params,
                from,
                to,
                seed,
            ))
        });
        // The whole budget even for RRT: the roadmap needs room to give way, not just the
        // first path.
        let budget = s.tree_params.samples;
        for _ in 0..SAMPLES_PER_PIECE {
            if stage.samples_done() >= budget {
                break;
            }
            stage.step();
        }
        if stage.samples_done() < budget {
            return Ok(None);
        }
        totals.samples += stage.samples_done() as u64;
        totals.nodes += stage.tree().len() as u64;
        self.trees.push(TreeSnapshot {
            agent,
            stage: k,
            edges: stage.tree().edges().collect(),
        });
        let goal = stage
            .goal_node()
            .ok_or(unreachable(stage.samples_done(), stage.tree().len()))?;
        self.blocks.push(tree_block(stage.tree(), goal, &s.ws));
        self.growing = None;
        Ok(None)
    }
}

/// Tree samples per piece of roadmap building, so that a page frame is never held for a
/// whole tree.
const SAMPLES_PER_PIECE: u32 = 500;

/// The roadmap of one block per stage, or the first stage whose block does not join its
/// start to its goal (a grid stage whose goal is walled off).
fn finish_roadmap(
    blocks: &[Block],
    stops: &[super::geometry::Point],
    speed: f64,
) -> Result<Roadmap, StageFailure> {
    let map = Roadmap::from_blocks(blocks, speed);
    if map.steps_to_finish(0, map.stops()[0]) != u32::MAX {
        return Ok(map);
    }
    let stage = (0..map.stages())
        .find(|&k| map.steps_to_finish(k, map.stops()[k]) == u32::MAX)
        .unwrap_or(0);
    Err(StageFailure {
        stage,
        from: stops[stage],
        to: stops[stage + 1],
        samples: 0,
        nodes: map.len(),
    })
}

/// The cell whose centre is `p` (stops are cell centres).
fn cell_of(p: super::geometry::Point) -> Cell {
    Cell::new(p.x.round() as i32, p.y.round() as i32)
}
