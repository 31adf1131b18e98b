//! Servos on one bus, answering instruction packets as the datasheet says a
//! protocol 1.0 servo does.
//!
//! * A packet acts on the servos whose `id` register is its ID (all of them
//!   for [`BROADCAST_ID`]); an ID nobody has gets no answer.
//! * Whether a status packet comes back: never for a broadcast; always for
//!   PING; for READ_DATA with `status_return_level` 1 or 2; for everything
//!   else with 2 only.
//! * The error byte: the instruction's own error (range, angle limit,
//!   checksum, instruction) ORed with the servo's alarms (input voltage,
//!   overheating, overload), which the simulation sets ([`Servo::alarms`]).
//! * A write that fails changes nothing ([`crate::table::Memory::write`]).
//!
//! What the simulation needs to know comes back as [`Event`]s: which bytes
//! of which servo were written (REG_WRITE's when its ACTION comes), and when
//! a SYNC_WRITE arrived (the lock-step clock's tick).

use crate::packet::{BROADCAST_ID, ErrorBits, Frame, Instruction, InstructionPacket, StatusPacket};
use crate::table::{DX117, Memory, Register, WriteError};

/// One servo: its control table, a pending REG_WRITE, its alarms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Servo {
    pub memory: Memory,
    registered: Option<(u8, Vec<u8>)>,
    /// Alarm bits the simulation sets ([`ErrorBits::INPUT_VOLTAGE`],
    /// [`ErrorBits::OVERHEATING`], [`ErrorBits::OVERLOAD`]), reported in
    /// every status packet.
    pub alarms: u8,
}

impl Servo {
    /// A servo of `table` at its factory values with ID `id`.
    pub fn new(table: &'static [Register], id: u8) -> Self {
        let mut memory = Memory::factory(table);
        memory.set_value("id", id as u16);
        Self { memory, registered: None, alarms: 0 }
    }

    /// A DX-117 at its factory values with ID `id`.
    pub fn dx117(id: u8) -> Self {
        Self::new(DX117, id)
    }

    /// Its ID now.
    pub fn id(&self) -> u8 {
        self.memory.value("id").unwrap_or(0) as u8
    }

    /// How long it waits before answering (s): 2 us per unit of `return_delay_time`.
    pub fn return_delay_s(&self) -> f64 {
        2e-6 * self.memory.value("return_delay_time").unwrap_or(0) as f64
    }

    fn status_level(&self) -> u16 {
        self.memory.value("status_return_level").unwrap_or(2)
    }

    fn answers(&self, instruction: Option<Instruction>) -> bool {
        match instruction {
            Some(Instruction::Ping) => true,
            Some(Instruction::ReadData) => self.status_level() >= 1,
            _ => self.status_level() >= 2,
        }
    }
}

fn write_error_bits(e: &WriteError) -> u8 {
    match e {
        WriteError::Range(_) => ErrorBits::RANGE,
        WriteError::AngleLimit { .. } => ErrorBits::ANGLE_LIMIT,
    }
}

/// What a frame did that the simulation must act on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Event {
    /// Bytes `address .. address + length` of the servo now at `id` changed.
    Written { id: u8, address: u8, length: u8 },
    /// A servo's table went back to the factory's (its ID is now 1).
    Reset { was_id: u8 },
    /// A SYNC_WRITE arrived (after its writes): one command period of the host.
    SyncWrite,
}

/// What handling a frame gave: the status packets to send back (in order)
/// and the events.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Outcome {
    pub replies: Vec<StatusPacket>,
    pub events: Vec<Event>,
}

/// The servos on one bus.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bus {
    pub servos: Vec<Servo>,
}

impl Bus {
    /// DX-117s with the given IDs.
    pub fn dx117(ids: impl IntoIterator<Item = u8>) -> Self {
        Self { servos: ids.into_iter().map(Servo::dx117).collect() }
    }

    /// Servos with the given IDs and tables (one bus may mix types of one
    /// protocol, as protocol 1.0 robots mix MX-28s and MX-64s).
    pub fn of(servos: impl IntoIterator<Item = (u8, &'static [Register])>) -> Self {
        Self { servos: servos.into_iter().map(|(id, table)| Servo::new(table, id)).collect() }
    }

    /// The servo with ID `id` now.
    pub fn servo(&self, id: u8) -> Option<&Servo> {
        self.servos.iter().find(|s| s.id() == id)
    }

    /// The servo with ID `id` now, to change.
    pub fn servo_mut(&mut self, id: u8) -> Option<&mut Servo> {
        self.servos.iter_mut().find(|s| s.id() == id)
    }

    /// Handles one frame from the parser.
    pub fn handle(&mut self, frame: &Frame) -> Outcome {
        match frame {
            Frame::Packet(p) => self.packet(p),
            Frame::BadChecksum { id, instruction, .. } => {
                let mut out = Outcome::default();
                if *id != BROADCAST_ID
                    && let Some(s) = self.servo(*id)
                    && s.answers(Instruction::from_code(*instruction))
                {
                    out.replies.push(StatusPacket {
                        id: *id,
                        error: ErrorBits(ErrorBits::CHECKSUM | s.alarms),
                        params: vec![],
                    });
                }
                out
            }
            Frame::Garbage(_) => Outcome::default(),
        }
    }

    fn packet(&mut self, p: &InstructionPacket) -> Outcome {
        let mut out = Outcome::default();
        let instruction = Instruction::from_code(p.instruction);
        if instruction == Some(Instruction::SyncWrite) {
            self.sync_write(p, &mut out);
            return out;
        }
        let broadcast = p.id == BROADCAST_ID;
        let targets: Vec<usize> =
            (0..self.servos.len()).filter(|&k| broadcast || self.servos[k].id() == p.id).collect();
        for k in targets {
            let s = &mut self.servos[k];
            let was_id = s.id();
            let (error, params) = match instruction {
                None => (ErrorBits::INSTRUCTION, vec![]),
                Some(i) => act(s, i, &p.params, &mut out.events),
            };
            if instruction == Some(Instruction::Reset) {
                out.events.push(Event::Reset { was_id });
            }
            if !broadcast && s.answers(instruction) {
                out.replies.push(StatusPacket { id: s.id(), error: ErrorBits(error | s.alarms), params });
            }
        }
        out
    }

    /// SYNC_WRITE: `address, length, (id, length bytes)*`, no answers.
    fn sync_write(&mut self, p: &InstructionPacket, out: &mut Outcome) {
        let [address, length, rest @ ..] = p.params.as_slice() else { return };
        let chunk = *length as usize + 1;
        if *length == 0 || !rest.len().is_multiple_of(chunk) {
            return;
        }
        for entry in rest.chunks(chunk) {
            if let Some(s) = self.servo_mut(entry[0])
                && s.memory.write(*address, &entry[1..]).is_ok()
            {
                out.events.push(Event::Written { id: entry[0], address: *address, length: *length });
            }
        }
        out.events.push(Event::SyncWrite);
    }
}

/// One instruction on one servo: its error bits and the status's parameters.
fn act(s: &mut Servo, i: Instruction, params: &[u8], events: &mut Vec<Event>) -> (u8, Vec<u8>) {
    match (i, params) {
        (Instruction::Ping, []) => (0, vec![]),
        (Instruction::ReadData, [address, length]) => match s.memory.read(*address, *length) {
            Some(bytes) => (0, bytes),
            None => (ErrorBits::RANGE, vec![]),
        },
        (Instruction::WriteData, [address, data @ ..]) if !data.is_empty() => match s.memory.write(*address, data) {
            Ok(()) => {
                events.push(Event::Written { id: s.id(), address: *address, length: data.len() as u8 });
                (0, vec![])
            }
            Err(e) => (write_error_bits(&e), vec![]),
        },
        (Instruction::RegWrite, [address, data @ ..]) if !data.is_empty() => {
            // Checked now (a bad one is refused at once), done on ACTION.
            let mut trial = s.memory.clone();
            match trial.write(*address, data) {
                Ok(()) => {
                    s.registered = Some((*address, data.to_vec()));
                    s.memory.set_value("registered_instruction", 1);
                    (0, vec![])
                }
                Err(e) => (write_error_bits(&e), vec![]),
            }
        }
        (Instruction::Action, []) => match s.registered.take() {
            Some((address, data)) => {
                s.memory.set_value("registered_instruction", 0);
                match s.memory.write(address, &data) {
                    Ok(()) => {
                        events.push(Event::Written { id: s.id(), address, length: data.len() as u8 });
                        (0, vec![])
                    }
                    Err(e) => (write_error_bits(&e), vec![]),
                }
            }
            None => (ErrorBits::INSTRUCTION, vec![]),
        },
        (Instruction::Reset, []) => {
            let alarms = s.alarms;
            *s = Servo::new(s.memory.table(), 1);
            s.alarms = alarms;
            (0, vec![])
        }
        // A known instruction with the wrong parameters.
        _ => (ErrorBits::INSTRUCTION, vec![]),
    }
}

/// The register named `name` of the DX-117's table (for adapters reading a
/// servo's goal, speed and compliance).
pub fn dx117_register(name: &str) -> Option<Register> {
    crate::table::register(DX117, name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packet::Parser;

    fn send(bus: &mut Bus, bytes: &[u8]) -> Outcome {
        let mut out = Outcome::default();
        for f in Parser::new().push(bytes) {
            let o = bus.handle(&f);
            out.replies.extend(o.replies);
            out.events.extend(o.events);
        }
        out
    }

    fn packet(id: u8, i: Instruction, params: &[u8]) -> Vec<u8> {
        InstructionPacket { id, instruction: i.code(), params: params.to_vec() }.to_bytes()
    }

    #[test]
    fn the_manuals_read_example_answers_as_printed() {
        // Reading the temperature of ID 1 at 32 C: the manual's status bytes.
        let mut bus = Bus::dx117([1]);
        bus.servos[0].memory.set_value("present_temperature", 32);
        let out = send(&mut bus, &[0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC]);
        assert_eq!(out.replies.len(), 1);
        assert_eq!(out.replies[0].to_bytes(), [0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB]);
    }

    #[test]
    fn twelve_servos_ping_and_an_unknown_id_is_silent() {
        let mut bus = Bus::dx117(1..=12);
        for id in 1..=12 {
            let out = send(&mut bus, &packet(id, Instruction::Ping, &[]));
            assert_eq!(out.replies, vec![StatusPacket { id, error: ErrorBits(0), params: vec![] }]);
        }
        assert!(send(&mut bus, &packet(13, Instruction::Ping, &[])).replies.is_empty());
        assert!(
            send(&mut bus, &packet(BROADCAST_ID, Instruction::Ping, &[])).replies.is_empty(),
            "broadcast: no answer"
        );
    }

    #[test]
    fn status_return_level_decides_who_answers() {
        let mut bus = Bus::dx117([1]);
        let write = packet(1, Instruction::WriteData, &[0x19, 1]); // LED on
        let read = packet(1, Instruction::ReadData, &[0x19, 1]);
        let ping = packet(1, Instruction::Ping, &[]);
        assert_eq!(send(&mut bus, &write).replies.len(), 1, "level 2: every instruction answers");
        send(&mut bus, &packet(1, Instruction::WriteData, &[16, 1]));
        assert!(send(&mut bus, &write).replies.is_empty(), "level 1: a write is silent");
        assert_eq!(send(&mut bus, &read).replies[0].params, vec![1], "level 1: a read answers");
        send(&mut bus, &packet(1, Instruction::WriteData, &[16, 0]));
        assert!(send(&mut bus, &read).replies.is_empty(), "level 0: a read is silent");
        assert_eq!(send(&mut bus, &ping).replies.len(), 1, "level 0: PING still answers");
    }

    #[test]
    fn errors_are_reported_and_change_nothing() {
        let mut bus = Bus::dx117([1]);
        let before = bus.clone();
        let err = |out: Outcome| out.replies[0].error;
        // goal 1024: range
        assert!(err(send(&mut bus, &packet(1, Instruction::WriteData, &[30, 0x00, 0x04]))).has(ErrorBits::RANGE));
        // unknown instruction 0x22: instruction error
        let unknown = InstructionPacket { id: 1, instruction: 0x22, params: vec![] }.to_bytes();
        assert!(err(send(&mut bus, &unknown)).has(ErrorBits::INSTRUCTION));
        // ACTION without a REG_WRITE
        assert!(err(send(&mut bus, &packet(1, Instruction::Action, &[]))).has(ErrorBits::INSTRUCTION));
        // a bad checksum
        let mut bad = packet(1, Instruction::ReadData, &[36, 2]);
        *bad.last_mut().unwrap() ^= 0x55;
        assert!(err(send(&mut bus, &bad)).has(ErrorBits::CHECKSUM));
        // alarms ride along on every answer
        bus.servos[0].alarms = ErrorBits::OVERLOAD;
        assert!(err(send(&mut bus, &packet(1, Instruction::Ping, &[]))).has(ErrorBits::OVERLOAD));
        bus.servos[0].alarms = 0;
        assert_eq!(bus, before);
    }

    #[test]
    fn reg_write_waits_for_action_and_reset_restores_the_factory() {
        let mut bus = Bus::dx117([1, 2]);
        send(&mut bus, &packet(1, Instruction::RegWrite, &[30, 0xF4, 0x01])); // goal 500 (the manual's example)
        assert_eq!(bus.servo(1).unwrap().memory.value("goal_position"), Some(512), "not yet");
        assert_eq!(bus.servo(1).unwrap().memory.value("registered_instruction"), Some(1));
        let out = send(&mut bus, &packet(BROADCAST_ID, Instruction::Action, &[]));
        assert_eq!(bus.servo(1).unwrap().memory.value("goal_position"), Some(500));
        assert_eq!(out.events, vec![Event::Written { id: 1, address: 30, length: 2 }]);
        // RESET: ID 2 becomes 1 again (two servos with ID 1 now, as on a real bus).
        send(&mut bus, &packet(2, Instruction::WriteData, &[28, 2, 2]));
        let out = send(&mut bus, &packet(2, Instruction::Reset, &[]));
        assert_eq!(out.events, vec![Event::Reset { was_id: 2 }]);
        assert_eq!(bus.servos[1].id(), 1);
        assert_eq!(bus.servos[1].memory.value("cw_compliance_slope"), Some(32));
    }

    #[test]
    fn an_mx_bus_answers_with_its_model_and_keeps_its_table_through_a_reset() {
        use crate::table::{MX28, MX64};
        // A Darwin-like bus: MX-28s and one MX-64 on protocol 1.0.
        let mut bus = Bus::of([(1, MX28), (2, MX28), (3, MX64)]);
        let ping = send(&mut bus, &packet(3, Instruction::Ping, &[]));
        assert_eq!(ping.replies.len(), 1);
        // READ_DATA of the model number: 310 (0x0136) for the MX-64.
        let read = send(&mut bus, &packet(3, Instruction::ReadData, &[0, 2]));
        assert_eq!(read.replies[0].params, vec![0x36, 0x01]);
        // The P gain (28) written and read back; a goal of 4000 lands (an MX's range).
        send(&mut bus, &packet(1, Instruction::WriteData, &[28, 128]));
        let out = send(&mut bus, &packet(1, Instruction::WriteData, &[30, 0xA0, 0x0F]));
        assert_eq!(out.replies[0].error.0, 0);
        assert_eq!(bus.servo(1).unwrap().memory.value("goal_position"), Some(4000));
        assert_eq!(bus.servo(1).unwrap().memory.value("p_gain"), Some(128));
        send(&mut bus, &packet(2, Instruction::Reset, &[]));
        assert_eq!(bus.servos[1].memory.value("model_number"), Some(29), "still an MX-28 after RESET");
        assert_eq!(bus.servos[1].memory.value("p_gain"), Some(32));
    }

    #[test]
    fn sync_write_sets_many_servos_without_answers() {
        // The manual's SYNC_WRITE example: goal position and moving speed of IDs 0-3.
        let bytes = [
            0xFF, 0xFF, 0xFE, 0x18, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00, 0x50, 0x01, 0x01, 0x20, 0x02, 0x60, 0x03, 0x02,
            0x30, 0x00, 0x70, 0x01, 0x03, 0x20, 0x02, 0x80, 0x03, 0x12,
        ];
        let mut bus = Bus::dx117(0..=3);
        let out = send(&mut bus, &bytes);
        assert!(out.replies.is_empty());
        assert_eq!(out.events.last(), Some(&Event::SyncWrite));
        let goal_speed = |id| {
            (bus.servo(id).unwrap().memory.value("goal_position"), bus.servo(id).unwrap().memory.value("moving_speed"))
        };
        assert_eq!(goal_speed(0), (Some(0x010), Some(0x150)));
        assert_eq!(goal_speed(1), (Some(0x220), Some(0x360)));
        assert_eq!(goal_speed(2), (Some(0x030), Some(0x170)));
        assert_eq!(goal_speed(3), (Some(0x220), Some(0x380)));
    }
}
