//! The virtual bus's DX-117 control table (`bus/src/table.rs`) and the servo
//! model's (`sim/src/servo`) state the same factory values: two places hold
//! the datasheet's defaults, this test shows they are the same.

use biped_bus::{DX117, Memory};
use biped_sim::servo::{ControlTable, POSITION_MIDDLE_UNITS};

#[test]
fn the_bus_and_the_servo_model_start_from_the_same_factory_control_table() {
    let m = Memory::factory(DX117);
    let v = |name: &str| m.value(name).unwrap_or_else(|| panic!("no register {name}"));
    let f = ControlTable::FACTORY;
    assert_eq!(v("cw_compliance_margin"), f.cw_margin as u16);
    assert_eq!(v("ccw_compliance_margin"), f.ccw_margin as u16);
    assert_eq!(v("cw_compliance_slope"), f.cw_slope as u16);
    assert_eq!(v("ccw_compliance_slope"), f.ccw_slope as u16);
    assert_eq!(v("punch"), f.punch);
    assert_eq!(v("torque_limit"), f.torque_limit);
    assert_eq!(v("goal_position") as f64, POSITION_MIDDLE_UNITS);
}
