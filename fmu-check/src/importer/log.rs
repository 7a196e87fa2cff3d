//! The log sink an instance's messages go to, and the callbacks that reach it.

use super::*;

/// Where one instance's log messages go: kept for error reports, and echoed
/// to stderr when `echo` is set (with status `echo_min_status` or above).
///
/// No lock: an FMU may log from any call and from any thread, also while
/// another of its threads logs or while the checker reads the messages, so
/// a message is pushed onto a lock-free list (one compare-and-swap) and an
/// echo is one write(2) of the whole line (no stderr lock either).
pub struct LogSink {
    /// Whether messages are echoed to stderr.
    pub echo: bool,
    /// The lowest status echoed.
    pub echo_min_status: c_int,
    /// The messages kept, newest first (a Treiber stack).
    newest: std::sync::atomic::AtomicPtr<LogNode>,
}

/// One kept message.
struct LogNode {
    line: String,
    older: *mut LogNode,
}

impl LogSink {
    /// Whether everything is echoed (LogLevel::All): the call trace too.
    pub fn echo_all(&self) -> bool {
        self.echo && self.echo_min_status == OK
    }

    /// A sink that echoes everything (`true`) or nothing.
    pub fn new(echo: bool) -> Box<Self> {
        Self::with_level(LogLevel::from(echo))
    }

    /// A sink that echoes what `level` says.
    pub fn with_level(level: LogLevel) -> Box<Self> {
        Box::new(Self {
            echo: level != LogLevel::Off,
            echo_min_status: if level == LogLevel::All { OK } else { WARNING },
            newest: std::sync::atomic::AtomicPtr::new(std::ptr::null_mut()),
        })
    }

    /// Every message so far, oldest first, and forgets them.
    pub fn take(&self) -> Vec<String> {
        use std::sync::atomic::Ordering;
        let mut node = self.newest.swap(std::ptr::null_mut(), Ordering::AcqRel);
        let mut lines = Vec::new();
        while !node.is_null() {
            // SAFETY: the swap made this list ours alone; each node was a Box.
            let boxed = unsafe { Box::from_raw(node) };
            node = boxed.older;
            lines.push(boxed.line);
        }
        lines.reverse();
        lines
    }

    /// Every message so far, oldest first (kept).
    pub fn messages(&self) -> Vec<String> {
        // Taken and put back: reading the list in place would race with a
        // take on another thread. (A message logged meanwhile by another
        // thread may then come before these.)
        let lines = self.take();
        for line in &lines {
            self.push(line.clone());
        }
        lines
    }

    /// The last message, if any (kept).
    pub fn last_message(&self) -> Option<String> {
        self.messages().pop()
    }

    fn push(&self, line: String) {
        use std::sync::atomic::Ordering;
        let node = Box::into_raw(Box::new(LogNode {
            line,
            older: std::ptr::null_mut(),
        }));
        let mut head = self.newest.load(Ordering::Acquire);
        loop {
            // SAFETY: `node` is ours until the exchange publishes it.
            unsafe { (*node).older = head };
            match self
                .newest
                .compare_exchange_weak(head, node, Ordering::AcqRel, Ordering::Acquire)
            {
                Ok(_) => return,
                Err(now) => head = now,
            }
        }
    }
}

impl Drop for LogSink {
    fn drop(&mut self) {
        self.take();
    }
}

// SAFETY: the list is only touched through atomics (push) or after an atomic
// swap made it one thread's own (take).
unsafe impl Send for LogSink {}
unsafe impl Sync for LogSink {}

/// Callbacks that log into `sink`, which must outlive every instance created
/// with them.
pub fn callbacks(sink: &LogSink) -> CallbackFunctions {
    CallbackFunctions {
        logger: Some(fmu_check_logger),
        allocate_memory: Some(allocate),
        free_memory: Some(free),
        step_finished: None,
        component_environment: sink as *const LogSink as *mut c_void,
    }
}

#[unsafe(no_mangle)]
extern "C" fn fmu_check_log_sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        let text = |p: *const c_char| {
            if p.is_null() {
                String::new()
            } else {
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        let (instance, category, message) = (text(instance), text(category), text(message));
        // SAFETY: env is the LogSink this importer handed to fmi2Instantiate.
        unsafe { &*(env as *const LogSink) }.record(&instance, status, &category, &message);
    });
}

impl LogSink {
    /// Keeps (and echoes, if asked) one message of an FMU.
    pub fn record(&self, instance: &str, status: c_int, category: &str, message: &str) {
        // FMI 3.0's logger has no instance name (the FMU puts it in the message).
        let prefix = if instance.is_empty() {
            String::new()
        } else {
            format!("[{instance}] ")
        };
        if self.echo && status >= self.echo_min_status {
            let echoed = format!("{prefix}{category}: {message}\n");
            // One write(2), no lock: a short write of a log line is lost, not waited on.
            unsafe { libc::write(2, echoed.as_ptr().cast(), echoed.len()) };
        }
        self.push(format!("{prefix}{category} status {status}: {message}"));
    }
}
