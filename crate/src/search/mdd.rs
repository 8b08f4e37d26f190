//! Multi-valued decision diagrams: for one robot, its constraints and a cost C, the states
//! (cell, stage) it can be in at each time 0..=C on some path of exactly cost C. A conflict
//! at a time where a robot's MDD is a single cell cannot be avoided by that robot without
//! paying more: that is what makes a conflict cardinal.

use super::constraints::{Constraint, ConstraintTable};
use super::distance::{AgentTask, SearchGrid, NONE};

/// One robot's MDD: for each time step up to its cost, the (cell, stage) states it can be in on
/// some path of exactly that cost.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mdd {
    /// States `stage * cells + cell` per time step, sorted.
    levels: Vec<Vec<u32>>,
    cells: u32,
    goal: u32,
}

impl Mdd {
    /// The only cell the robot can be in at `t` on any path of this cost, if there is one.
    /// After the cost, the robot is parked on its goal.
    pub fn single_cell(&self, t: u32) -> Option<u32> {
        let Some(level) = self.levels.get(t as usize) else {
            return Some(self.goal);
        };
        let first = *level.first()? % self.cells;
        level
            .iter()
            .all(|&s| s % self.cells == first)
            .then_some(first)
    }

    /// Memory the MDD takes: itself, its levels' buffers and its shared-pointer box.
    pub fn bytes(&self) -> u64 {
        let levels: usize = self
            .levels
            .iter()
            .map(|level| std::mem::size_of_val(level) + level.capacity() * 4)
            .sum();
        (std::mem::size_of::<Mdd>() + 16 + levels) as u64
    }

    /// The path cost C the MDD was built for, in time steps.
    pub fn cost(&self) -> u32 {
        self.levels.len() as u32 - 1
    }

    /// Cells (not stages) the robot may be in at `t`.
    pub fn cells_at(&self, t: u32) -> Vec<u32> {
        let mut v: Vec<u32> = match self.levels.get(t as usize) {
            Some(level) => level.iter().map(|&s| s % self.cells).collect(),
            None => vec![self.goal],
        };
        v.sort_unstable();
        v.dedup();
        v
    }

    /// May the robot be in `cell` at `t` (`t` at most the cost) on a path of this cost?
    pub fn has_cell(&self, t: u32, cell: u32) -> bool {
        self.levels
            .get(t as usize)
            .is_some_and(|level| level.iter().any(|&s| s % self.cells == cell))
    }

    /// Does every pair of paths of these two MDDs conflict (a vertex or a swap), so that the
    /// two robots together must pay more than alone? The WDG's dependency test (Li et al.
    /// 2019), by merging the MDDs level by level. Moves are read off the levels (a cell next
    /// to or equal to one a level before), which can only add joint paths: "dependent" is
    /// never claimed wrongly.
    pub fn always_conflicts_with(&self, other: &Mdd, grid: &SearchGrid) -> bool {
        if self.is_empty() || other.is_empty() {
            return false;
        }
        let end = self.cost().max(other.cost());
        let step = |from: u32, to: u32| from == to || grid.neighbours[from as usize].contains(&to);
        let mut joint = vec![(self.cells_at(0)[0], other.cells_at(0)[0])];
        for t in 1..=end {
            let (mine, theirs) = (self.cells_at(t), other.cells_at(t));
            let mut next = Vec::new();
            for &(a, b) in &joint {
                for &na in mine.iter().filter(|&&n| step(a, n)) {
                    for &nb in theirs.iter().filter(|&&n| step(b, n)) {
                        if na != nb && (na, nb) != (b, a) {
                            next.push((na, nb));
                        }
                    }
                }
            }
            next.sort_unstable();
            next.dedup();
            if next.is_empty() {
                return true;
            }
            joint = next;
        }
        false
    }

    /// Is there no path of this cost at all (the constraints rule every one out)?
    pub fn is_empty(&self) -> bool {
        self.levels.iter().any(|l| l.is_empty())
    }
}

/// Calls `f` on each state reachable from state `s` by a move (or wait) allowed when
/// arriving at `t`, until `f` returns true; says whether it did.
fn successors(
    grid: &SearchGrid,
    task: &AgentTask,
    table: &ConstraintTable,
    s: u32,
    t: u32,
    mut f: impl FnMut(u32) -> bool,
) -> bool {
    let cells = grid.cell_count() as u32;
    let (cell, stage) = (s % cells, s / cells);
    let nbs = grid.neighbours[cell as usize];
    let moves = std::iter::once((cell, None)).chain(
        nbs.into_iter()
            .enumerate()
            .filter(|&(_, n)| n != NONE)
            .map(|(d, n)| (n, Some(d))),
    );
    for (to, d) in moves {
        if table.move_banned(to, d, t) {
            continue;
        }
        if f(task.advance(to, stage) * cells + to) {
            return true;
        }
    }
    false
}

/// Reusable workspace for building MDDs.
#[derive(Debug, Default)]
pub struct MddBuilder {
    table: ConstraintTable,
    stamp: Vec<u32>,
    generation: u32,
}

impl MddBuilder {
    fn next_generation(&mut self, size: usize) -> u32 {
        if self.stamp.len() < size {
            self.stamp.resize(size, 0);
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        self.generation
    }

    /// The MDD of `task` under `constraints` for paths of exactly `cost` steps.
    pub fn build(
        &mut self,
        grid: &SearchGrid,
        task: &AgentTask,
        constraints: &[Constraint],
        cost: u32,
    ) -> Mdd {
        let cells = grid.cell_count() as u32;
        let size = cells as usize * task.stage_count() as usize;
        self.table.rebuild(grid, task.goal(), constraints.iter());
        let state = |cell: u32, stage: u32| stage * cells + cell;
        let fits = |s: u32, t: u32| {
            let r = task.remaining(s % cells, s / cells);
            r != NONE && t + r <= cost
        };
        let mut levels: Vec<Vec<u32>> = Vec::with_capacity(cost as usize + 1);
        let start = state(task.start, task.start_stage());
        levels.push(
            if fits(start, 0) && !self.table.vertex_banned(task.start, 0) {
                vec![start]
            } else {
                vec![]
            },
        );
        for t in 1..=cost {
            let gen = self.next_generation(size);
            let mut next = Vec::new();
            for &s in &levels[t as usize - 1] {
                let stamp = &mut self.stamp;
                successors(grid, task, &self.table, s, t, |n| {
                    if stamp[n as usize] != gen && fits(n, t) {
                        stamp[n as usize] = gen;
                        next.push(n);
                    }
                    false
                });
            }
            levels.push(next);
        }
        let end = state(task.goal(), task.final_stage());
        let last = levels.last_mut().expect("level 0 exists");
        last.retain(|&s| s == end);
        if !self.table.may_finish_at(cost) {
            last.clear();
        }
        for t in (0..cost).rev() {
            let gen = self.next_generation(size);
            for &s in &levels[t as usize + 1] {
                self.stamp[s as usize] = gen;
            }
            let (table, stamp) = (&self.table, &self.stamp);
            levels[t as usize]
                .retain(|&s| successors(grid, task, table, s, t + 1, |n| stamp[n as usize] == gen));
        }
        for level in &mut levels {
            level.sort_unstable();
        }
        Mdd {
            levels,
            cells,
            goal: task.goal(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Cell, Grid};
    use crate::scenario::Agent;

    #[test]
    fn an_open_grid_has_many_cells_midway_and_one_at_each_end() {
        let sg = SearchGrid::new(&Grid::new(3, 3).unwrap());
        let task = AgentTask::new(&sg, &Agent::new(1, Cell::new(0, 0), Cell::new(2, 2))).unwrap();
        let mdd = MddBuilder::default().build(&sg, &task, &[], 4);
        assert_eq!(mdd.single_cell(0), Some(0));
        assert_eq!(mdd.single_cell(4), Some(8));
        assert_eq!(mdd.single_cell(9), Some(8));
        assert_eq!(mdd.cells_at(2), vec![2, 4, 6]);
        assert_eq!(mdd.single_cell(2), None);
    }

    #[test]
    fn a_corridor_is_one_cell_wide_and_a_ban_empties_it() {
        let sg = SearchGrid::new(&Grid::new(4, 1).unwrap());
        let task = AgentTask::new(&sg, &Agent::new(1, Cell::new(0, 0), Cell::new(3, 0))).unwrap();
        let mut b = MddBuilder::default();
        let mdd = b.build(&sg, &task, &[], 3);
        assert!((0..=3).all(|t| mdd.single_cell(t) == Some(t)));
        let banned = b.build(&sg, &task, &[Constraint::Vertex { cell: 2, t: 2 }], 3);
        assert!(banned.is_empty());
        // With one more step it waits once before cell 2, so it is on cell 1 at t = 2.
        let longer = b.build(&sg, &task, &[Constraint::Vertex { cell: 2, t: 2 }], 4);
        assert_eq!(longer.cells_at(1), vec![0, 1]);
        assert_eq!(longer.single_cell(2), Some(1));
    }

    #[test]
    fn robots_swapping_in_a_corridor_always_conflict_and_in_the_open_they_need_not() {
        let mut b = MddBuilder::default();
        let mdds = |sg: &SearchGrid, b: &mut MddBuilder, a: (Cell, Cell), c: (Cell, Cell), cost| {
            let ta = AgentTask::new(sg, &Agent::new(1, a.0, a.1)).unwrap();
            let tc = AgentTask::new(sg, &Agent::new(2, c.0, c.1)).unwrap();
            (b.build(sg, &ta, &[], cost), b.build(sg, &tc, &[], cost))
        };
        let corridor = SearchGrid::new(&Grid::new(4, 1).unwrap());
        let ends = (Cell::new(0, 0), Cell::new(3, 0));
        let (m1, m2) = mdds(&corridor, &mut b, ends, (ends.1, ends.0), 3);
        assert!(m1.always_conflicts_with(&m2, &corridor));
        // On a 3 × 3 grid, robots crossing corners to corners can take different sides.
        let open = SearchGrid::new(&Grid::new(3, 3).unwrap());
        let (m1, m2) = mdds(
            &open,
            &mut b,
            (Cell::new(0, 0), Cell::new(2, 2)),
            (Cell::new(2, 2), Cell::new(0, 0)),
            4,
        );
        assert!(!m1.always_conflicts_with(&m2, &open));
    }
}
