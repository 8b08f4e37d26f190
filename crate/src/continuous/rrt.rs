//! RRT: add the sample, steered one step from its nearest node, when the swept disk along
//! that edge is free. Stops at the first path to the goal (see `StageSearch::is_done`).

use super::geometry::Point;
use super::tree::{Extension, Rejection, StageSearch};

/// Adds one sample; returns the nearest node and what happened.
pub fn extend(s: &mut StageSearch, sample: Point) -> (u32, Extension) {
    let nearest = s.tree.nearest(sample);
    let from = s.tree.node(nearest).point;
    let point = s.steer(from, sample);
    let why = if point == from {
        Some(Rejection::AlreadyInTree)
    } else if !s.ws.point_free(point) {
        Some(Rejection::PointBlocked)
    } else if !s.ws.segment_free(from, point) {
        Some(Rejection::EdgeBlocked)
    } else {
        None
    };
    let extension = match why {
        Some(why) => Extension::Rejected { point, why },
        None => {
            let cost = s.tree.node(nearest).cost + from.dist(point);
            let id = s.add_node(point, nearest, cost);
            Extension::Added {
                id,
                point,
                parent: nearest,
            }
        }
    };
    (nearest, extension)
}
