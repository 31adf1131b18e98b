//! `biped simulate`'s `report.json`: the sim crate's `SimReport` (every field, SI
//! or with its unit in the name) with the scenario and the checked expectations.

use crate::scenario::Scenario;
use crate::scenario::expect::{self, Check};
use biped_sim::SimRun;
use serde_json::json;

/// `report.json`: the sim crate's report with the scenario and the checked expectations.
pub fn report_json(scenario: &Scenario, run: &SimRun, checks: &[Check]) -> serde_json::Value {
    let mut v = serde_json::to_value(&run.report).expect("the report serialises");
    let obj = v.as_object_mut().expect("the report is an object");
    obj.insert(
        "scenario".into(),
        json!({"name": scenario.name, "source": scenario.source, "description": scenario.description}),
    );
    obj.insert("expectations".into(), serde_json::to_value(checks).expect("checks serialise"));
    obj.insert("expectations_hold".into(), json!(expect::all_hold(checks)));
    v
}
