//! A servo's control table: its registers as data (address, size, EEPROM or
//! RAM, who may write it, the values it takes, the factory default), so a
//! second servo family (the X series on protocol 2.0) is one more table, not
//! more code.
//!
//! The DX-117's ([`DX117`]) is the protocol 1.0 layout the AX, RX and DX
//! series share (ROBOTIS e-manual, DX-117 control table): EEPROM at 0-23,
//! RAM at 24-49, two-byte values little-endian (L then H). Defaults: the
//! e-manual's; the model number 117 is the DX-117's. The firmware version is
//! not published for this servo: [`DX117_FIRMWARE`] is a stand-in.
//!
//! The MX series on protocol 1.0 ([`MX28`], [`MX64`], [`MX106`]) keeps that
//! layout with a PID position loop where the compliance was and positions of
//! 4096 counts a turn. The X series speaks protocol 2.0 (another packet
//! format, four-byte registers up to address 600+): a table of its own and
//! another packet layer, not here yet.

/// Which memory a register lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Area {
    /// Kept through power cycles; locked by `Lock`.
    Eeprom,
    /// Reset at power-on.
    Ram,
}

/// Who may write a register.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    Read,
    ReadWrite,
}

/// One register.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Register {
    pub name: &'static str,
    pub address: u8,
    /// 1 or 2 bytes.
    pub size: u8,
    pub area: Area,
    pub access: Access,
    /// The factory value (for a read-only register: its value at power-on).
    pub default: u16,
    /// The values a write may set (inclusive).
    pub min: u16,
    pub max: u16,
}

/// One row of a table: `range` is (min, max).
const fn reg(
    name: &'static str,
    address: u8,
    size: u8,
    area: Area,
    access: Access,
    default: u16,
    range: (u16, u16),
) -> Register {
    Register { name, address, size, area, access, default, min: range.0, max: range.1 }
}

use Access::{Read as R, ReadWrite as RW};
use Area::{Eeprom as E, Ram as M};

/// A stand-in firmware version (the DX-117's is not published).
pub const DX117_FIRMWARE: u16 = 30;

/// The DX-117's registers (protocol 1.0; ROBOTIS e-manual). Gaps (10, 19, 45)
/// are reserved: reading them gives 0, writing them is a range error.
pub const DX117: &[Register] = &[
    reg("model_number", 0, 2, E, R, 117, (117, 117)),
    reg("firmware_version", 2, 1, E, R, DX117_FIRMWARE, (0, 255)),
    reg("id", 3, 1, E, RW, 1, (0, 253)),
    reg("baud_rate", 4, 1, E, RW, 34, (0, 254)),
    reg("return_delay_time", 5, 1, E, RW, 250, (0, 254)),
    reg("cw_angle_limit", 6, 2, E, RW, 0, (0, 1023)),
    reg("ccw_angle_limit", 8, 2, E, RW, 1023, (0, 1023)),
    reg("highest_limit_temperature", 11, 1, E, RW, 80, (0, 150)),
    reg("lowest_limit_voltage", 12, 1, E, RW, 60, (50, 250)),
    reg("highest_limit_voltage", 13, 1, E, RW, 190, (50, 250)),
    reg("max_torque", 14, 2, E, RW, 1023, (0, 1023)),
    reg("status_return_level", 16, 1, E, RW, 2, (0, 2)),
    reg("alarm_led", 17, 1, E, RW, 36, (0, 127)),
    reg("alarm_shutdown", 18, 1, E, RW, 36, (0, 127)),
    reg("down_calibration", 20, 2, E, R, 0, (0, 65535)),
    reg("up_calibration", 22, 2, E, R, 0, (0, 65535)),
    reg("torque_enable", 24, 1, M, RW, 0, (0, 1)),
    reg("led", 25, 1, M, RW, 0, (0, 1)),
    reg("cw_compliance_margin", 26, 1, M, RW, 1, (0, 254)),
    reg("ccw_compliance_margin", 27, 1, M, RW, 1, (0, 254)),
    reg("cw_compliance_slope", 28, 1, M, RW, 32, (1, 254)),
    reg("ccw_compliance_slope", 29, 1, M, RW, 32, (1, 254)),
    reg("goal_position", 30, 2, M, RW, 512, (0, 1023)),
    reg("moving_speed", 32, 2, M, RW, 0, (0, 1023)),
    reg("torque_limit", 34, 2, M, RW, 1023, (0, 1023)),
    reg("present_position", 36, 2, M, R, 512, (0, 1023)),
    reg("present_speed", 38, 2, M, R, 0, (0, 2047)),
    reg("present_load", 40, 2, M, R, 0, (0, 2047)),
    reg("present_voltage", 42, 1, M, R, 148, (0, 255)),
    reg("present_temperature", 43, 1, M, R, 25, (0, 255)),
    reg("registered_instruction", 44, 1, M, RW, 0, (0, 1)),
    reg("moving", 46, 1, M, R, 0, (0, 1)),
    reg("lock", 47, 1, M, RW, 0, (0, 1)),
    reg("punch", 48, 2, M, RW, 32, (0, 1023)),
];

/// The MX series' model numbers on protocol 1.0 (ROBOTIS e-manual: MX-28 29,
/// MX-64 310, MX-106 320).
pub const MX28_MODEL_NUMBER: u16 = 29;
pub const MX64_MODEL_NUMBER: u16 = 310;
pub const MX106_MODEL_NUMBER: u16 = 320;
/// A stand-in firmware version for the MX series (protocol 1.0 firmware is
/// 30-41 on servos sold since 2012; which one changes nothing modelled here).
pub const MX_FIRMWARE: u16 = 41;

/// The MX series' protocol 1.0 table (ROBOTIS e-manual, "MX-28 (Protocol 1.0)",
/// "MX-64 / MX-106 (Protocol 1.0)"), with the model number of each type
/// ([`mx28`], [`mx64`], [`mx106`]). The AX / DX layout with its compliance
/// replaced by a PID position loop: D, I and P gains at 26, 27, 28 (P factory
/// 32); positions 0..4095 over 360 deg (2048 = the middle), speeds in units of
/// 0.114 rpm; `goal_acceleration` at 73. The MX-64's and MX-106's current and
/// torque-control registers (68-71) and the MX-106's drive mode (10) are not
/// in it: a write there is a range error (torque control is not simulated).
/// Reserved bytes (10, 19, 23, 29, 45, 50-72) read 0, refuse writes. Two
/// departures from the e-manual, both loud: the P gain takes 1..=254 (the
/// e-manual allows 0, a servo without position control, which the servo
/// model does not have: a range error rather than a silently other servo),
/// and the multi-turn offset is stored as its two bytes (0..=65535, the
/// e-manual's signed -24576..=24576; multi-turn is not simulated).
macro_rules! mx_table {
    ($model:expr) => {
        &[
            reg("model_number", 0, 2, E, R, $model, ($model, $model)),
            reg("firmware_version", 2, 1, E, R, MX_FIRMWARE, (0, 255)),
            reg("id", 3, 1, E, RW, 1, (0, 253)),
            reg("baud_rate", 4, 1, E, RW, 34, (0, 254)),
            reg("return_delay_time", 5, 1, E, RW, 250, (0, 254)),
            reg("cw_angle_limit", 6, 2, E, RW, 0, (0, 4095)),
            reg("ccw_angle_limit", 8, 2, E, RW, 4095, (0, 4095)),
            reg("highest_limit_temperature", 11, 1, E, RW, 80, (0, 100)),
            reg("lowest_limit_voltage", 12, 1, E, RW, 60, (50, 160)),
            reg("highest_limit_voltage", 13, 1, E, RW, 160, (50, 160)),
            reg("max_torque", 14, 2, E, RW, 1023, (0, 1023)),
            reg("status_return_level", 16, 1, E, RW, 2, (0, 2)),
            reg("alarm_led", 17, 1, E, RW, 36, (0, 127)),
            reg("alarm_shutdown", 18, 1, E, RW, 36, (0, 127)),
            reg("multi_turn_offset", 20, 2, E, RW, 0, (0, 65535)),
            reg("resolution_divider", 22, 1, E, RW, 1, (1, 4)),
            reg("torque_enable", 24, 1, M, RW, 0, (0, 1)),
            reg("led", 25, 1, M, RW, 0, (0, 1)),
            reg("d_gain", 26, 1, M, RW, 0, (0, 254)),
            reg("i_gain", 27, 1, M, RW, 0, (0, 254)),
            reg("p_gain", 28, 1, M, RW, 32, (1, 254)),
            reg("goal_position", 30, 2, M, RW, 2048, (0, 4095)),
            reg("moving_speed", 32, 2, M, RW, 0, (0, 1023)),
            reg("torque_limit", 34, 2, M, RW, 1023, (0, 1023)),
            reg("present_position", 36, 2, M, R, 2048, (0, 4095)),
            reg("present_speed", 38, 2, M, R, 0, (0, 2047)),
            reg("present_load", 40, 2, M, R, 0, (0, 2047)),
            reg("present_voltage", 42, 1, M, R, 120, (0, 255)),
            reg("present_temperature", 43, 1, M, R, 25, (0, 255)),
            reg("registered_instruction", 44, 1, M, RW, 0, (0, 1)),
            reg("moving", 46, 1, M, R, 0, (0, 1)),
            reg("lock", 47, 1, M, RW, 0, (0, 1)),
            reg("punch", 48, 2, M, RW, 0, (0, 1023)),
            reg("goal_acceleration", 73, 1, M, RW, 0, (0, 254)),
        ]
    };
}

/// The MX-28's table (protocol 1.0): [`mx_table!`] with model number 29.
pub const MX28: &[Register] = mx_table!(MX28_MODEL_NUMBER);
/// The MX-64's (model number 310).
pub const MX64: &[Register] = mx_table!(MX64_MODEL_NUMBER);
/// The MX-106's (model number 320).
pub const MX106: &[Register] = mx_table!(MX106_MODEL_NUMBER);

/// The register at `name` in `table`.
pub fn register(table: &[Register], name: &str) -> Option<Register> {
    table.iter().copied().find(|r| r.name == name)
}

/// Why a write changed nothing.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WriteError {
    /// An address past the table, a reserved or read-only byte, a value
    /// outside a register's range, or an EEPROM byte while `Lock` is set.
    #[error("range: {0}")]
    Range(String),
    /// A goal position outside the angle limits.
    #[error("angle limit: goal {goal} outside [{cw}, {ccw}]")]
    AngleLimit { goal: u16, cw: u16, ccw: u16 },
}

/// A servo's memory over its table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Memory {
    table: &'static [Register],
    bytes: Vec<u8>,
}

impl Memory {
    /// The memory at its factory values.
    pub fn factory(table: &'static [Register]) -> Self {
        let end = table.iter().map(|r| (r.address + r.size) as usize).max().unwrap_or(0);
        let mut m = Self { table, bytes: vec![0; end] };
        for r in table {
            m.set(r, r.default);
        }
        m
    }

    /// The table it is a memory of.
    pub fn table(&self) -> &'static [Register] {
        self.table
    }

    /// The table's size in bytes.
    pub fn len(&self) -> usize {
        self.bytes.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    /// A register's value.
    pub fn get(&self, r: &Register) -> u16 {
        let a = r.address as usize;
        if r.size == 2 { u16::from_le_bytes([self.bytes[a], self.bytes[a + 1]]) } else { self.bytes[a] as u16 }
    }

    /// A register's value by name (`None`: no such register).
    pub fn value(&self, name: &str) -> Option<u16> {
        register(self.table, name).map(|r| self.get(&r))
    }

    /// Sets a register (the servo's own side: present position, moving, ...;
    /// no access or range check).
    pub fn set(&mut self, r: &Register, value: u16) {
        let a = r.address as usize;
        if r.size == 2 {
            self.bytes[a..a + 2].copy_from_slice(&value.to_le_bytes());
        } else {
            self.bytes[a] = value as u8;
        }
    }

    /// Sets a register by name (the servo's own side). Panics on a name not in
    /// the table: a programming error, not input.
    pub fn set_value(&mut self, name: &str, value: u16) {
        let r = register(self.table, name).unwrap_or_else(|| panic!("no register {name}"));
        self.set(&r, value);
    }

    /// Reads `length` bytes from `address`, `None` past the table.
    pub fn read(&self, address: u8, length: u8) -> Option<Vec<u8>> {
        let (a, n) = (address as usize, length as usize);
        self.bytes.get(a..a + n).map(<[u8]>::to_vec)
    }

    /// Writes `data` at `address` as a host does: all of it or, on any
    /// error, none of it. A register written in part keeps its other byte.
    pub fn write(&mut self, address: u8, data: &[u8]) -> Result<(), WriteError> {
        let (a, n) = (address as usize, data.len());
        if n == 0 || a + n > self.bytes.len() {
            return Err(WriteError::Range(format!("{n} bytes at {a}: the table has {}", self.bytes.len())));
        }
        let locked = self.value("lock") == Some(1);
        let mut next = self.clone();
        next.bytes[a..a + n].copy_from_slice(data);
        for byte in a..a + n {
            let Some(r) =
                self.table.iter().find(|r| (r.address as usize..(r.address + r.size) as usize).contains(&byte))
            else {
                return Err(WriteError::Range(format!("address {byte} is reserved")));
            };
            if r.access == Access::Read {
                return Err(WriteError::Range(format!("{} (address {byte}) is read-only", r.name)));
            }
            if locked && r.area == Area::Eeprom {
                return Err(WriteError::Range(format!("{} is EEPROM and `lock` is set", r.name)));
            }
        }
        for r in self.table.iter().filter(|r| (r.address as usize) < a + n && a < (r.address + r.size) as usize) {
            let v = next.get(r);
            if v < r.min || v > r.max {
                return Err(WriteError::Range(format!("{} = {v}: expected {}..={}", r.name, r.min, r.max)));
            }
            if r.name == "goal_position" {
                let (cw, ccw) =
                    (next.value("cw_angle_limit").unwrap_or(0), next.value("ccw_angle_limit").unwrap_or(1023));
                if v < cw || v > ccw {
                    return Err(WriteError::AngleLimit { goal: v, cw, ccw });
                }
            }
        }
        *self = next;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No two registers overlap, each default is in its range, the areas
    /// split at 24 (EEPROM below, RAM from there).
    fn assert_well_formed(table: &[Register]) {
        let mut owner = [None; 128];
        for r in table {
            for b in r.address..r.address + r.size {
                assert!(owner[b as usize].replace(r.name).is_none(), "{} overlaps at {b}", r.name);
            }
            assert!(r.min <= r.default && r.default <= r.max, "{}: default out of range", r.name);
            assert_eq!(r.area == Area::Eeprom, r.address < 24, "{}", r.name);
        }
    }

    #[test]
    fn the_table_is_well_formed() {
        assert_well_formed(DX117);
        assert_eq!(Memory::factory(DX117).len(), 50);
    }

    #[test]
    fn the_mx_tables_are_well_formed_and_differ_only_in_the_model_number() {
        // The e-manual's MX (protocol 1.0) layout: P gain 32 at 28, goal
        // acceleration at 73 (so 74 bytes), the middle 2048 of 0..4095.
        for (table, model) in [(MX28, 29), (MX64, 310), (MX106, 320)] {
            assert_well_formed(table);
            let m = Memory::factory(table);
            assert_eq!(m.len(), 74);
            assert_eq!(m.value("model_number"), Some(model));
            assert_eq!(m.read(28, 1), Some(vec![32]), "P gain");
            assert_eq!(m.read(8, 2), Some(vec![0xFF, 0x0F]), "CCW angle limit 4095");
            assert_eq!(m.value("goal_position"), Some(2048));
            assert_eq!(m.value("cw_compliance_slope"), None, "no compliance on an MX");
        }
        let mut m = Memory::factory(MX28);
        // goal 4095 lands, 4096 is a range error; a reserved byte (50) refuses
        m.write(30, &[0xFF, 0x0F]).unwrap();
        assert!(matches!(m.write(30, &[0x00, 0x10]), Err(WriteError::Range(_))));
        assert!(matches!(m.write(50, &[0]), Err(WriteError::Range(_))));
        assert!(matches!(m.write(28, &[0]), Err(WriteError::Range(_))), "P gain 0 is refused here (see mx_table!)");
    }

    #[test]
    fn factory_values_read_back_little_endian() {
        let m = Memory::factory(DX117);
        assert_eq!(m.read(0, 2), Some(vec![117, 0]));
        assert_eq!(m.read(8, 2), Some(vec![0xFF, 0x03]), "CCW angle limit 1023");
        assert_eq!(m.value("cw_compliance_slope"), Some(32));
        assert_eq!(m.value("punch"), Some(32));
        assert_eq!(m.read(49, 2), None, "past the table");
    }

    #[test]
    fn a_bad_write_changes_nothing() {
        let mut m = Memory::factory(DX117);
        let before = m.clone();
        // goal position 1024 (0x0400): out of range
        assert!(matches!(m.write(30, &[0x00, 0x04]), Err(WriteError::Range(_))));
        // a read-only register
        assert!(matches!(m.write(36, &[0, 0]), Err(WriteError::Range(_))));
        // a reserved byte inside a longer write: none of it lands
        assert!(matches!(m.write(9, &[0x03, 0x00]), Err(WriteError::Range(_))));
        // past the end
        assert!(matches!(m.write(49, &[0, 0]), Err(WriteError::Range(_))));
        assert_eq!(m, before);
        // a goal outside the angle limits
        m.write(8, &[0x00, 0x02]).unwrap(); // CCW limit 512
        let limited = m.clone();
        assert_eq!(m.write(30, &[0x01, 0x02]), Err(WriteError::AngleLimit { goal: 513, cw: 0, ccw: 512 }));
        assert_eq!(m, limited);
        // the lock: EEPROM refuses, RAM takes it
        m.write(47, &[1]).unwrap();
        assert!(matches!(m.write(3, &[7]), Err(WriteError::Range(_))));
        m.write(28, &[2, 2]).unwrap();
        assert_eq!((m.value("cw_compliance_slope"), m.value("ccw_compliance_slope")), (Some(2), Some(2)));
    }

    #[test]
    fn a_two_byte_register_written_in_part_keeps_its_other_byte() {
        let mut m = Memory::factory(DX117);
        m.write(30, &[0x00, 0x02]).unwrap(); // 512
        m.write(30, &[0x10]).unwrap(); // low byte only
        assert_eq!(m.value("goal_position"), Some(0x0210));
    }
}
