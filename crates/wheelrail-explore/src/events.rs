//! Server-sent events: one hub that every open `GET /api/events` stream listens to, so a
//! sweep's progress and points reach the page as they happen.

use std::io::Write;
use std::sync::Mutex;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::time::Duration;

/// A keep-alive comment is sent when no event came for this long.
pub const KEEP_ALIVE: Duration = Duration::from_secs(15);

/// The subscribers of the event streams.
#[derive(Default)]
pub struct Hub {
    subscribers: Mutex<Vec<Sender<String>>>,
}

/// One event in the text/event-stream format: `event: NAME`, one `data:` line (JSON has no
/// raw newlines), a blank line.
pub fn format_event(name: &str, data: &serde_json::Value) -> String {
    format!("event: {name}\ndata: {data}\n\n")
}

impl Hub {
    /// Sends an event to every open stream; streams that closed are dropped.
    pub fn send(&self, name: &str, data: &serde_json::Value) {
        let text = format_event(name, data);
        let mut subs = self.subscribers.lock().unwrap_or_else(|e| e.into_inner());
        subs.retain(|s| s.send(text.clone()).is_ok());
    }

    /// A new stream's receiving end.
    pub fn subscribe(&self) -> Receiver<String> {
        let (tx, rx) = channel();
        self.subscribers
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(tx);
        rx
    }

    /// Writes events from `rx` to `out` until the peer goes away or `stop` says so.
    pub fn pump<W: Write>(rx: &Receiver<String>, out: &mut W, stop: &dyn Fn() -> bool) {
        if out
            .write_all(b"retry: 2000\n\n")
            .and_then(|_| out.flush())
            .is_err()
        {
            return;
        }
        let mut quiet = Duration::ZERO;
        let tick = Duration::from_millis(500);
        while !stop() {
            let chunk = match rx.recv_timeout(tick) {
                Ok(text) => text,
                Err(RecvTimeoutError::Timeout) => {
                    quiet += tick;
                    if quiet < KEEP_ALIVE {
                        continue;
                    }
                    ": keep-alive\n\n".to_string()
                }
                Err(RecvTimeoutError::Disconnected) => return,
            };
            quiet = Duration::ZERO;
            if out
                .write_all(chunk.as_bytes())
                .and_then(|_| out.flush())
                .is_err()
            {
                return;
            }
        }
    }
}
