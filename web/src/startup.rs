//! Which scenario the page opens with: a shared link's scenario, else the last one edited
//! (localStorage), else the default example. A link that cannot be read still opens the page,
//! with the reason shown.

use crate::app::{AppProps, SHARE_PARAMETER, STORAGE_KEY};
use crate::browser::{self, TextFile};
use crate::examples::{DEFAULT_EXAMPLE, EXAMPLES};
use crate::scenario_files;
use planlab::grid::Grid;
use planlab::scenario::Scenario;

pub fn initial_props() -> AppProps {
    let mut notice = None;
    if let Some(text) = browser::hash_parameter(SHARE_PARAMETER) {
        match parse("shared link", text) {
            Ok(props) => return props,
            Err(message) => notice = Some(message.into()),
        }
    }
    if let Some(text) = browser::load_stored(STORAGE_KEY) {
        // A stored scenario that no longer reads (an older format) is simply not restored.
        if let Ok(mut props) = parse("restored from last visit", text) {
            props.notice = notice;
            return props;
        }
    }
    let example = &EXAMPLES[DEFAULT_EXAMPLE];
    match parse(example.title, example.yaml.to_owned()) {
        Ok(mut props) => {
            props.notice = notice;
            props
        }
        // Only a broken build gets here (a test reads every example); show an empty arena
        // with the reason rather than a blank page.
        Err(message) => AppProps {
            scenario: Scenario::new(
                Grid::new(10, 10).unwrap_or_else(|_| unreachable!("10 × 10 is a valid size")),
                Vec::new(),
            ),
            source: "empty arena".into(),
            notice: Some(message.into()),
        },
    }
}

fn parse(source: &str, text: String) -> Result<AppProps, String> {
    let file = TextFile {
        name: format!("{source}.yaml"),
        text,
    };
    let (scenario, _) = scenario_files::import(&[file]).map_err(|m| format!("{source}: {m}"))?;
    Ok(AppProps {
        scenario,
        source: source.to_owned().into(),
        notice: None,
    })
}
