use planlab_web::app::App;
use planlab_web::startup::initial_props;

fn main() {
    yew::Renderer::<App>::with_props(initial_props()).render();
}
