//! CCBS's roadmaps made a piece at a time: per robot, one block per stage from the stage's
//! planner (a grid block, or an RRT / RRT* tree grown [`SAMPLES_PER_PIECE`] samples per
//! piece), so that the page can spread the roadmaps over frames.

use super::ccbs::{CcbsSetup, LowLevelTotals};
use super::hybrid::StagePlanner;
use super::roadmap::{grid_block, tree_block, Block, Roadmap, CONNECT_RADIUS};
use super::spatial::BucketGrid;
use super::task::StageFailure;
use super::tree::{derive_seed, Extension, StageSearch, TreeAlgo, TreeEvent};
use super::TreeSnapshot;
use crate::grid::Cell;

/// A robot's roadmap being made, one piece per [`Ccbs::advance`].
pub(super) struct RoadmapBuild {
    pub(super) agent: usize,
    /// One per stage done so far.
    blocks: Vec<Block>,
    pub(super) trees: Vec<TreeSnapshot>,
    /// The tree of the next stage, while it grows, and when it last changed the roadmap.
    growing: Option<(Box<StageSearch>, Settling)>,
}

/// When a growing stage tree last changed what its roadmap block would be: a node at least
/// [`COVERAGE`] from every node noted so far (new room to give way in), or a best path
/// [`SETTLED_GAIN`] shorter than the last one noted. A tree that has done neither for
/// [`PATIENCE`] samples and has reached its goal stops (the sample budget still caps it):
/// growing every tree to the whole budget took most of a small scenario's planning time.
struct Settling {
    /// The nodes noted, each farther than [`COVERAGE`] from the others.
    kept: BucketGrid,
    best: f64,
    changed_at: u32,
}

/// Samples without a change (see [`Settling`]) after which a roadmap's tree stops.
pub const PATIENCE: u32 = 1000;
/// A node this far from every node noted so far is new room.
pub const COVERAGE: f64 = 1.0;
/// A best path counts as shorter when it is shorter by this fraction.
pub const SETTLED_GAIN: f64 = 0.01;

impl Settling {
    fn new(stage: &StageSearch, ws: &super::workspace::Workspace) -> Self {
        let mut kept = BucketGrid::new(ws.bounds(), CONNECT_RADIUS);
        kept.insert(stage.start());
        Settling {
            kept,
            best: f64::INFINITY,
            changed_at: 0,
        }
    }

    /// Notes what sample `event` did; whether the tree has settled.
    fn note(&mut self, stage: &StageSearch, event: &TreeEvent, near: &mut Vec<u32>) -> bool {
        let at = stage.samples_done();
        if let Extension::Added { point, .. } = event.extension {
            self.kept.within(point, COVERAGE, near);
            if near.is_empty() {
                self.kept.insert(point);
                self.changed_at = at;
            }
        }
        if let Some(c) = stage.best_cost() {
            if c < self.best * (1.0 - SETTLED_GAIN) {
                self.best = c;
                self.changed_at = at;
            }
        }
        stage.goal_node().is_some() && at - self.changed_at >= PATIENCE
    }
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
        let (stage, settling) = self.growing.get_or_insert_with(|| {
            // The seeds of planning each robot alone (`rrt`, `rrt-star`).
            let seed = derive_seed(derive_seed(s.seed, &[agent as u64, 0]), &[k as u64]);
            let stage = StageSearch::new(s.ws.clone(), algo, s.tree_params, from, to, seed);
            let settling = Settling::new(&stage, &s.ws);
            (Box::new(stage), settling)
        });
        // Beyond the first path even for RRT: the roadmap needs room to give way. The tree
        // grows until it settles (see `Settling`) or the sample budget is spent.
        let budget = s.tree_params.samples;
        let mut settled = false;
        let mut near = Vec::new();
        for _ in 0..SAMPLES_PER_PIECE {
            if stage.samples_done() >= budget {
                break;
            }
            let event = stage.step();
            if settling.note(stage, &event, &mut near) {
                settled = true;
                break;
            }
        }
        if !settled && stage.samples_done() < budget {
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
