//! Dynamixel protocol 1.0 packets (ROBOTIS e-manual, "Protocol 1.0"; the
//! thesis robot's PDA talks to its DX-117s this way, ch. 4.2).
//!
//! ```text
//! instruction: 0xFF 0xFF ID LENGTH INSTRUCTION PARAM_1 .. PARAM_N CHECKSUM
//! status:      0xFF 0xFF ID LENGTH ERROR       PARAM_1 .. PARAM_N CHECKSUM
//! LENGTH = N + 2,  CHECKSUM = !(ID + LENGTH + INSTRUCTION|ERROR + sum PARAM_i) (low byte)
//! ```
//!
//! The device side is written here (no crate answers protocol 1.0 as a servo:
//! `rustypot`, `dynamixel_sdk` and `dynamixel2` are host-side, and
//! `dynamixel2` speaks protocol 2.0 only). [`Parser`] takes bytes as they
//! arrive and yields every frame, never losing sync: after garbage or a
//! corrupt packet it drops one byte and looks for the next header.

/// The broadcast ID: every servo acts, none answers.
pub const BROADCAST_ID: u8 = 0xFE;

/// The instructions of protocol 1.0 a DX-117 knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Instruction {
    /// 0x01: answer with a status packet.
    Ping,
    /// 0x02: read `length` bytes from `address`.
    ReadData,
    /// 0x03: write bytes from `address`.
    WriteData,
    /// 0x04: write them on the next ACTION.
    RegWrite,
    /// 0x05: do the registered write.
    Action,
    /// 0x06: the control table back to the factory's (ID 1).
    Reset,
    /// 0x83: one write to many servos (broadcast only).
    SyncWrite,
}

impl Instruction {
    /// The instruction byte.
    pub fn code(self) -> u8 {
        match self {
            Self::Ping => 0x01,
            Self::ReadData => 0x02,
            Self::WriteData => 0x03,
            Self::RegWrite => 0x04,
            Self::Action => 0x05,
            Self::Reset => 0x06,
            Self::SyncWrite => 0x83,
        }
    }

    /// The instruction for a byte, `None` for one the servo does not know.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0x01 => Self::Ping,
            0x02 => Self::ReadData,
            0x03 => Self::WriteData,
            0x04 => Self::RegWrite,
            0x05 => Self::Action,
            0x06 => Self::Reset,
            0x83 => Self::SyncWrite,
            _ => return None,
        })
    }
}

/// The error byte of a status packet (protocol 1.0 bits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ErrorBits(pub u8);

impl ErrorBits {
    /// Bit 0: the supply is outside the voltage limits.
    pub const INPUT_VOLTAGE: u8 = 1 << 0;
    /// Bit 1: a goal position outside the angle limits.
    pub const ANGLE_LIMIT: u8 = 1 << 1;
    /// Bit 2: hotter than the temperature limit.
    pub const OVERHEATING: u8 = 1 << 2;
    /// Bit 3: a value or an address out of range.
    pub const RANGE: u8 = 1 << 3;
    /// Bit 4: the instruction packet's checksum is wrong.
    pub const CHECKSUM: u8 = 1 << 4;
    /// Bit 5: the load exceeds the torque limit.
    pub const OVERLOAD: u8 = 1 << 5;
    /// Bit 6: an unknown instruction, or ACTION without a REG_WRITE.
    pub const INSTRUCTION: u8 = 1 << 6;

    /// Whether `bit` is set.
    pub fn has(self, bit: u8) -> bool {
        self.0 & bit != 0
    }
}

/// The checksum of a packet's `ID LENGTH INSTRUCTION|ERROR PARAMS` bytes.
pub fn checksum(body: &[u8]) -> u8 {
    !body.iter().fold(0u8, |s, b| s.wrapping_add(*b))
}

/// An instruction packet as received (the instruction byte kept as sent: an
/// unknown one is answered with the instruction error).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InstructionPacket {
    pub id: u8,
    pub instruction: u8,
    pub params: Vec<u8>,
}

impl InstructionPacket {
    /// The packet's bytes on the wire.
    pub fn to_bytes(&self) -> Vec<u8> {
        frame(self.id, self.instruction, &self.params)
    }
}

/// A status packet, a servo's answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StatusPacket {
    pub id: u8,
    pub error: ErrorBits,
    pub params: Vec<u8>,
}

impl StatusPacket {
    /// The packet's bytes on the wire.
    pub fn to_bytes(&self) -> Vec<u8> {
        frame(self.id, self.error.0, &self.params)
    }
}

fn frame(id: u8, code: u8, params: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(params.len() + 6);
    out.extend([0xFF, 0xFF, id, (params.len() + 2) as u8, code]);
    out.extend_from_slice(params);
    out.push(checksum(&out[2..]));
    out
}

/// What the parser found in the byte stream.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Frame {
    /// A whole instruction packet with a good checksum.
    Packet(InstructionPacket),
    /// A packet whose checksum is wrong (as received, `bytes`); its ID, if a
    /// servo has it, answers with the checksum error.
    BadChecksum { id: u8, instruction: u8, bytes: Vec<u8> },
    /// Bytes that are no packet (dropped to find the next header).
    Garbage(Vec<u8>),
}

/// A byte-stream parser for instruction packets.
#[derive(Clone, Debug, Default)]
pub struct Parser {
    buf: Vec<u8>,
    garbage: Vec<u8>,
}

impl Parser {
    /// A parser with nothing buffered.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes `bytes` as they arrive; returns every frame they complete, in order.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Frame> {
        self.buf.extend_from_slice(bytes);
        let mut out = Vec::new();
        loop {
            // A header: 0xFF 0xFF then an ID that is not 0xFF (a third 0xFF is
            // the header's first byte again: drop one and look on).
            if self.buf.len() < 2 {
                break;
            }
            if self.buf[0] != 0xFF || self.buf[1] != 0xFF {
                self.drop_one();
                continue;
            }
            if self.buf.len() < 4 {
                break;
            }
            if self.buf[2] == 0xFF {
                self.drop_one();
                continue;
            }
            let len = self.buf[3] as usize;
            if len < 2 {
                self.drop_one();
                continue;
            }
            let total = len + 4;
            if self.buf.len() < total {
                break;
            }
            let body = &self.buf[2..total - 1];
            let frame = if checksum(body) == self.buf[total - 1] {
                Frame::Packet(InstructionPacket {
                    id: self.buf[2],
                    instruction: self.buf[4],
                    params: self.buf[5..total - 1].to_vec(),
                })
            } else {
                Frame::BadChecksum { id: self.buf[2], instruction: self.buf[4], bytes: self.buf[..total].to_vec() }
            };
            self.flush_garbage(&mut out);
            match frame {
                f @ Frame::Packet(_) => {
                    self.buf.drain(..total);
                    out.push(f);
                }
                // The length may be what is corrupt: drop only the header's
                // first byte, so a good packet inside is still found.
                f @ Frame::BadChecksum { .. } => {
                    self.buf.remove(0);
                    out.push(f);
                }
                Frame::Garbage(_) => unreachable!("built above as a packet or a bad checksum"),
            }
        }
        out
    }

    /// The line has gone quiet (a host sends a packet in one go): a partial
    /// packet still buffered was no packet (garbage with a header and a long
    /// length, say). Drops bytes from the front until what is left parses
    /// whole, so packets that arrived behind it are found; returns them.
    pub fn idle(&mut self) -> Vec<Frame> {
        let mut out = Vec::new();
        while !self.buf.is_empty() {
            self.drop_one();
            out.extend(self.push(&[]));
        }
        self.flush_garbage(&mut out);
        out
    }

    /// Whether a partial packet is buffered.
    pub fn has_partial(&self) -> bool {
        !self.buf.is_empty()
    }

    /// Ends the stream: what is buffered is garbage.
    pub fn finish(&mut self) -> Vec<Frame> {
        self.garbage.append(&mut self.buf);
        let mut out = Vec::new();
        self.flush_garbage(&mut out);
        out
    }

    fn drop_one(&mut self) {
        self.garbage.push(self.buf.remove(0));
    }

    fn flush_garbage(&mut self, out: &mut Vec<Frame>) {
        if !self.garbage.is_empty() {
            out.push(Frame::Garbage(std::mem::take(&mut self.garbage)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Worked examples of the protocol 1.0 manual (AX-12 / DX series e-manual,
    // "Examples"): the bytes as printed there, an independent reference for
    // the framing and the checksum.
    const PING_1: [u8; 6] = [0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB];
    const PING_1_STATUS: [u8; 6] = [0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC];
    const READ_TEMPERATURE_1: [u8; 8] = [0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC];
    const TEMPERATURE_32_STATUS: [u8; 7] = [0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB];
    const SET_ID_1_BROADCAST: [u8; 8] = [0xFF, 0xFF, 0xFE, 0x04, 0x03, 0x03, 0x01, 0xF6];
    const RESET_0: [u8; 6] = [0xFF, 0xFF, 0x00, 0x02, 0x06, 0xF7];
    const ACTION_BROADCAST: [u8; 6] = [0xFF, 0xFF, 0xFE, 0x02, 0x05, 0xFA];

    #[test]
    fn the_manuals_examples_frame_and_check_as_printed() {
        let ping = InstructionPacket { id: 1, instruction: Instruction::Ping.code(), params: vec![] };
        assert_eq!(ping.to_bytes(), PING_1);
        let read = InstructionPacket { id: 1, instruction: Instruction::ReadData.code(), params: vec![0x2B, 0x01] };
        assert_eq!(read.to_bytes(), READ_TEMPERATURE_1);
        let set_id = InstructionPacket { id: BROADCAST_ID, instruction: 0x03, params: vec![0x03, 0x01] };
        assert_eq!(set_id.to_bytes(), SET_ID_1_BROADCAST);
        assert_eq!(InstructionPacket { id: 0, instruction: 0x06, params: vec![] }.to_bytes(), RESET_0);
        assert_eq!(
            InstructionPacket { id: BROADCAST_ID, instruction: 0x05, params: vec![] }.to_bytes(),
            ACTION_BROADCAST
        );
        assert_eq!(StatusPacket { id: 1, error: ErrorBits(0), params: vec![] }.to_bytes(), PING_1_STATUS);
        assert_eq!(StatusPacket { id: 1, error: ErrorBits(0), params: vec![0x20] }.to_bytes(), TEMPERATURE_32_STATUS);
    }

    #[test]
    fn a_header_with_a_long_length_is_dropped_when_the_line_goes_quiet() {
        // Garbage `FF FF 00` claims a 255-byte packet and swallows the ping
        // after it (property test's minimal case); the idle line frees it.
        let mut p = Parser::new();
        let mut bytes = vec![0xFF, 0xFF, 0x00];
        bytes.extend(InstructionPacket { id: 0, instruction: 0, params: vec![] }.to_bytes());
        assert!(p.push(&bytes).is_empty());
        assert!(p.has_partial());
        let frames = p.idle();
        assert_eq!(frames.last(), Some(&Frame::Packet(InstructionPacket { id: 0, instruction: 0, params: vec![] })));
        assert!(!p.has_partial());
    }

    #[test]
    fn a_packet_split_anywhere_is_parsed_once_whole() {
        for cut in 0..=READ_TEMPERATURE_1.len() {
            let mut p = Parser::new();
            let mut frames = p.push(&READ_TEMPERATURE_1[..cut]);
            frames.extend(p.push(&READ_TEMPERATURE_1[cut..]));
            assert_eq!(
                frames,
                vec![Frame::Packet(InstructionPacket { id: 1, instruction: 0x02, params: vec![0x2B, 0x01] })],
                "cut at {cut}"
            );
        }
    }

    #[test]
    fn garbage_and_bad_checksums_are_reported_and_the_next_packet_is_found() {
        let mut bytes = vec![0x00, 0x12, 0xFF, 0x34];
        let mut bad = PING_1.to_vec();
        bad[5] ^= 0x01;
        bytes.extend(&bad);
        bytes.extend([0xFF, 0xFF, 0xFF]); // an extra 0xFF before a header
        bytes.extend(&PING_1[2..]);
        let frames = Parser::new().push(&bytes);
        assert_eq!(frames[0], Frame::Garbage(vec![0x00, 0x12, 0xFF, 0x34]));
        assert!(matches!(frames[1], Frame::BadChecksum { id: 1, instruction: 0x01, .. }), "{frames:?}");
        assert_eq!(frames.last(), Some(&Frame::Packet(InstructionPacket { id: 1, instruction: 1, params: vec![] })));
    }
}
