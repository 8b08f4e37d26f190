//! The planner worker's entry point (see `planlab_web::planner_worker`).

fn main() {
    planlab_web::planner_worker::register();
}
