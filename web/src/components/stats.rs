//! The figures of the plan on screen: sum of costs, the lab's cost, makespan.

use crate::playback::figures;
use planlab::plan::Plan;
use std::rc::Rc;
use yew::prelude::*;

#[derive(Properties, PartialEq)]
pub struct StatsProps {
    pub plan: Rc<Plan>,
    pub source: AttrValue,
    pub on_export: Callback<()>,
    /// Download the per-stage files; `None` when the scenario has no fetch points.
    pub on_export_stages: Option<Callback<()>>,
}

#[function_component]
pub fn Stats(props: &StatsProps) -> Html {
    let (sum_of_costs, lab_cost, makespan) = figures(&props.plan);
    html! {
        <section class="panel stats" aria-label="Plan">
            <div class="panel-head">
                <h2>{ "Plan" }</h2>
                <button class="small" data-cmd="export-plan" title="Download cbs_output.yaml (the lab's format)"
                        onclick={props.on_export.reform(|_: MouseEvent| ())}>{ "⇩ cbs_output.yaml" }</button>
            </div>
            <p class="note">{ &props.source }</p>
            if let Some(on_stages) = &props.on_export_stages {
                <button class="small" data-cmd="export-stages"
                        title="Download one schedule per stage (cbs_output_fetch_1.yaml, …), as the robot script loads them"
                        onclick={on_stages.reform(|_: MouseEvent| ())}>{ "⇩ stage files" }</button>
            }
            <dl class="figures">
                <div><dt>{ "sum of costs" }</dt><dd data-stat="sum-of-costs">{ sum_of_costs }</dd></div>
                <div><dt>{ "lab cost" }</dt><dd data-stat="lab-cost">{ lab_cost }</dd></div>
                <div><dt>{ "makespan" }</dt><dd data-stat="makespan">{ makespan }</dd></div>
            </dl>
        </section>
    }
}
