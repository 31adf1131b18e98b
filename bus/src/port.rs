//! The bus on a pseudo-terminal: what a host program opens as it would a USB
//! adapter's `/dev/ttyUSB0` (Linux; `openpty(3)`).
//!
//! [`Port::open`] makes a pty in raw mode and a symlink to its device at the
//! path asked for. The server keeps the device side open too, so a host that
//! closes the port and opens it again finds the same bus (and the server's
//! reads never fail for a missing reader). A path that already names a live
//! device is refused (another bus, or a real adapter); a symlink left by a
//! killed server (its device gone) is replaced. The symlink is removed when
//! the port is dropped.

use std::fs::File;
use std::io::{Read, Write};
use std::os::fd::{AsFd, OwnedFd};
use std::path::{Path, PathBuf};
use std::time::Duration;

use nix::poll::{PollFd, PollFlags, PollTimeout, poll};
use nix::pty::openpty;
use nix::sys::termios::{SetArg, cfmakeraw, tcgetattr, tcsetattr};

/// What can go wrong opening or serving a port.
#[derive(Debug, thiserror::Error)]
pub enum BusError {
    /// The path already names a device that exists (a live bus or a real adapter).
    #[error("{path}: already a device ({target}); stop the other `biped bus` or choose another --port")]
    PortInUse { path: PathBuf, target: PathBuf },
    /// The path exists and is not a symlink this program would replace.
    #[error("{path}: exists and is not a symlink to a pty; choose another --port")]
    PathTaken { path: PathBuf },
    /// An operating-system call failed.
    #[error("{what}: {source}")]
    Os { what: String, source: std::io::Error },
}

fn os(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> BusError {
    let what = what.into();
    move |source| BusError::Os { what, source }
}

/// A pty serving the bus, with its symlink.
#[derive(Debug)]
pub struct Port {
    master: File,
    _slave: OwnedFd,
    device: PathBuf,
    link: PathBuf,
}

impl Port {
    /// A new pty in raw mode, `link` a symlink to its device.
    pub fn open(link: &Path) -> Result<Self, BusError> {
        if let Ok(meta) = std::fs::symlink_metadata(link) {
            if !meta.file_type().is_symlink() {
                return Err(BusError::PathTaken { path: link.to_path_buf() });
            }
            let target = std::fs::read_link(link).map_err(os(format!("reading {}", link.display())))?;
            if target.exists() {
                return Err(BusError::PortInUse { path: link.to_path_buf(), target });
            }
            std::fs::remove_file(link).map_err(os(format!("removing the stale {}", link.display())))?;
        }
        let pty = openpty(None, None).map_err(|e| BusError::Os { what: "openpty".into(), source: e.into() })?;
        let mut raw =
            tcgetattr(pty.slave.as_fd()).map_err(|e| BusError::Os { what: "tcgetattr".into(), source: e.into() })?;
        cfmakeraw(&mut raw);
        tcsetattr(pty.slave.as_fd(), SetArg::TCSANOW, &raw)
            .map_err(|e| BusError::Os { what: "tcsetattr".into(), source: e.into() })?;
        let device = nix::unistd::ttyname(pty.slave.as_fd())
            .map_err(|e| BusError::Os { what: "ttyname".into(), source: e.into() })?;
        std::os::unix::fs::symlink(&device, link).map_err(os(format!(
            "linking {} to {}",
            link.display(),
            device.display()
        )))?;
        Ok(Self { master: File::from(pty.master), _slave: pty.slave, device, link: link.to_path_buf() })
    }

    /// The pty's device (what the symlink points to).
    pub fn device(&self) -> &Path {
        &self.device
    }

    /// The symlink the host opens.
    pub fn link(&self) -> &Path {
        &self.link
    }

    /// Reads what the host sent, waiting at most `timeout`; 0 bytes when
    /// nothing came.
    pub fn read(&mut self, buf: &mut [u8], timeout: Duration) -> Result<usize, BusError> {
        let ms = u16::try_from(timeout.as_millis()).unwrap_or(u16::MAX);
        let mut fds = [PollFd::new(self.master.as_fd(), PollFlags::POLLIN)];
        let ready = poll(&mut fds, PollTimeout::from(ms))
            .map_err(|e| BusError::Os { what: "poll".into(), source: e.into() })?;
        if ready == 0 {
            return Ok(0);
        }
        self.master.read(buf).map_err(os("reading the pty"))
    }

    /// Sends bytes to the host.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), BusError> {
        self.master.write_all(bytes).map_err(os("writing the pty"))?;
        self.master.flush().map_err(os("writing the pty"))
    }
}

impl Port {
    /// One turn of a server: reads what arrived (waiting at most `timeout`),
    /// answers each frame it completes at once, in order, and returns the
    /// frames with what they did (for the log and the simulation). When
    /// nothing arrives for `timeout`, a partial packet buffered is dropped
    /// ([`crate::Parser::idle`]), as a servo's receive timeout does.
    /// [`Port::read_frames`] then [`Port::answer`].
    pub fn pump(
        &mut self,
        parser: &mut crate::Parser,
        bus: &mut crate::Bus,
        timeout: Duration,
    ) -> Result<Vec<(crate::Frame, crate::Outcome)>, BusError> {
        let frames = self.read_frames(parser, timeout)?;
        self.answer(bus, frames)
    }

    /// The first half of [`Port::pump`]: the frames completed by what arrived
    /// within `timeout` (none is no error). A server that shares its bus
    /// with another thread waits here without holding the bus.
    pub fn read_frames(
        &mut self,
        parser: &mut crate::Parser,
        timeout: Duration,
    ) -> Result<Vec<crate::Frame>, BusError> {
        let mut buf = [0u8; 512];
        let n = self.read(&mut buf, timeout)?;
        // Nothing for a whole `timeout`: a partial packet is no packet.
        Ok(if n == 0 && parser.has_partial() { parser.idle() } else { parser.push(&buf[..n]) })
    }

    /// The second half of [`Port::pump`]: `bus` handles each frame in order
    /// and its replies go out at once.
    pub fn answer(
        &mut self,
        bus: &mut crate::Bus,
        frames: Vec<crate::Frame>,
    ) -> Result<Vec<(crate::Frame, crate::Outcome)>, BusError> {
        let mut out = Vec::with_capacity(frames.len());
        for frame in frames {
            let outcome = bus.handle(&frame);
            for r in &outcome.replies {
                self.write_all(&r.to_bytes())?;
            }
            out.push((frame, outcome));
        }
        Ok(out)
    }
}

impl Drop for Port {
    fn drop(&mut self) {
        if std::fs::read_link(&self.link).is_ok_and(|t| t == self.device) {
            let _ = std::fs::remove_file(&self.link);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Bus, Parser};

    fn temp_link(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("biped-bus-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("ttyBIPED")
    }

    #[test]
    fn a_host_opening_the_link_pings_a_servo_through_the_pty() {
        let link = temp_link("ping");
        let mut port = Port::open(&link).expect("a pty");
        // The host side: opens the symlink as a serial port, sends PING 1.
        let mut host = std::fs::OpenOptions::new().read(true).write(true).open(&link).expect("the link opens");
        host.write_all(&[0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB]).unwrap();
        // The server: parse, answer.
        let (mut bus, mut parser) = (Bus::dx117([1]), Parser::new());
        for _ in 0..50 {
            if !port.pump(&mut parser, &mut bus, Duration::from_millis(20)).unwrap().is_empty() {
                break;
            }
        }
        let mut answer = [0u8; 6];
        host.read_exact(&mut answer).unwrap();
        assert_eq!(answer, [0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC], "the manual's PING status");
        // A second server on the same path is refused while this one lives.
        assert!(matches!(Port::open(&link), Err(BusError::PortInUse { .. })));
        drop(port);
        assert!(std::fs::symlink_metadata(&link).is_err(), "the link goes with the port");
    }

    #[test]
    fn a_stale_link_is_replaced_and_a_plain_file_refused() {
        let link = temp_link("stale");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink("/dev/pts/this-device-does-not-exist", &link).unwrap();
        let port = Port::open(&link).expect("a dangling symlink is replaced");
        drop(port);
        std::fs::write(&link, b"not a pty").unwrap();
        assert!(matches!(Port::open(&link), Err(BusError::PathTaken { .. })));
        std::fs::remove_file(&link).unwrap();
    }
}
