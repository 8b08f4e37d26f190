//! The fetch-and-delivery challenge's score: the time until every robot has stopped at its
//! goal, plus 10 s for each wall collision and 20 s for each robot–robot collision. Lower is
//! better.

use crate::robot::collision::{Collision, CollisionKind};
use serde::Serialize;

/// Seconds added to the score for each robot–wall collision.
pub const WALL_PENALTY_S: f64 = 10.0;
/// Seconds added to the score for each robot–robot collision.
pub const ROBOT_PENALTY_S: f64 = 20.0;

/// The challenge's score of one run, with its parts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Score {
    /// When the last robot stopped at its goal; `None` if some robot never did.
    pub finish_time_s: Option<f64>,
    /// How many robot–wall contact episodes the run had.
    pub wall_collisions: usize,
    /// How many robot–robot contact episodes the run had.
    pub robot_collisions: usize,
    /// finish time + penalties; `None` when not every robot finished, because the challenge
    /// gives no score for an unfinished run.
    pub total_s: Option<f64>,
}

impl Score {
    /// From each robot's finish time (`None` = did not finish) and every contact episode.
    pub fn new(finish_times: &[Option<f64>], collisions: &[Collision]) -> Score {
        let count = |kind| collisions.iter().filter(|c| c.kind == kind).count();
        let wall_collisions = count(CollisionKind::Wall);
        let robot_collisions = count(CollisionKind::Robot);
        let finish_time_s = finish_times
            .iter()
            .try_fold(0.0f64, |latest, t| t.map(|t| latest.max(t)));
        let penalty =
            wall_collisions as f64 * WALL_PENALTY_S + robot_collisions as f64 * ROBOT_PENALTY_S;
        Score {
            finish_time_s,
            wall_collisions,
            robot_collisions,
            total_s: finish_time_s.map(|t| t + penalty),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::AgentName;

    fn hit(kind: CollisionKind) -> Collision {
        Collision {
            kind,
            who: vec![AgentName::Int(1)],
            robots: vec![0],
            time_s: 1.0,
            x: 0.0,
            y: 0.0,
        }
    }

    #[test]
    fn latest_finish_plus_penalties() {
        let hits = [
            hit(CollisionKind::Wall),
            hit(CollisionKind::Robot),
            hit(CollisionKind::Wall),
        ];
        let s = Score::new(&[Some(30.5), Some(41.0)], &hits);
        assert_eq!(s.finish_time_s, Some(41.0));
        assert_eq!((s.wall_collisions, s.robot_collisions), (2, 1));
        assert_eq!(s.total_s, Some(41.0 + 20.0 + 20.0));
    }

    #[test]
    fn an_unfinished_robot_means_no_score() {
        let s = Score::new(&[Some(3.0), None], &[]);
        assert_eq!(s.finish_time_s, None);
        assert_eq!(s.total_s, None);
        assert_eq!(Score::new(&[Some(3.0)], &[]).total_s, Some(3.0));
    }
}
