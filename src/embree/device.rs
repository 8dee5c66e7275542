//! The Embree device: created with a config string, its errors collected by a callback.

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::{Arc, Mutex};

use super::error::EmbreeError;
use super::sys;

/// A handle to one Embree device; cheap to clone, released when the last clone drops.
#[derive(Clone)]
pub struct Device {
    inner: Arc<DeviceInner>,
}

struct DeviceInner {
    raw: sys::RTCDevice,
    // Boxed so that the addresses handed to Embree as the callbacks' user pointers never move.
    errors: Box<ErrorLog>,
    memory: Box<MemoryMonitor>,
}

/// The bytes Embree holds for the device's scenes, as its memory monitor callback reports them.
#[derive(Default)]
struct MemoryMonitor {
    current: AtomicI64,
    peak: AtomicI64,
}

/// Bytes Embree held for a device's scenes: now, and at most so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MemoryUse {
    pub current_bytes: u64,
    pub peak_bytes: u64,
}

/// The latest message Embree reported through the error callback.
#[derive(Default)]
struct ErrorLog {
    last_message: Mutex<Option<String>>,
}

// SAFETY: an RTCDevice may be used from any thread (Embree's device functions are
// thread-safe); the error log behind its callback's user pointer is a Mutex and the memory
// monitor's counters are atomics.
unsafe impl Send for DeviceInner {}
// SAFETY: as above; DeviceInner offers no method that mutates without synchronisation.
unsafe impl Sync for DeviceInner {}

unsafe extern "C" fn record_error(user: *mut c_void, code: sys::RTCError, message: *const c_char) {
    let text = if message.is_null() {
        format!("{code:?}")
    } else {
        // SAFETY: Embree passes a NUL-terminated string that is valid for this call.
        unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned()
    };
    // SAFETY: `user` is the ErrorLog boxed in DeviceInner, which outlives the device.
    let log = unsafe { &*(user as *const ErrorLog) };
    if let Ok(mut last) = log.last_message.lock() {
        *last = Some(text);
    }
}

/// Called by Embree's build threads for every allocation (bytes > 0) and release (< 0).
unsafe extern "C" fn record_memory(user: *mut c_void, bytes: isize, _post: bool) -> bool {
    // SAFETY: `user` is the MemoryMonitor boxed in DeviceInner, which outlives the device.
    let monitor = unsafe { &*(user as *const MemoryMonitor) };
    let now = monitor.current.fetch_add(bytes as i64, Ordering::Relaxed) + bytes as i64;
    monitor.peak.fetch_max(now, Ordering::Relaxed);
    true
}

impl Device {
    /// A device with Embree's default configuration.
    pub fn new() -> Result<Self, EmbreeError> {
        Self::with_config("")
    }

    /// A device with an Embree config string such as `"threads=1,verbose=0"`.
    pub fn with_config(config: &str) -> Result<Self, EmbreeError> {
        let c_config = CString::new(config).map_err(|_| EmbreeError::ConfigContainsNul(config.into()))?;
        // SAFETY: c_config is a valid NUL-terminated string that lives across the call.
        let raw = unsafe { sys::rtcNewDevice(c_config.as_ptr()) };
        if raw.is_null() {
            // SAFETY: a NULL device asks for this thread's error of the failed creation.
            let code = unsafe { sys::rtcGetDeviceError(std::ptr::null_mut()) };
            return Err(EmbreeError::Embree {
                operation: "device creation",
                code: format!("{code:?}"),
                message: format!("rtcNewDevice rejected the config {config:?}"),
            });
        }
        let errors = Box::<ErrorLog>::default();
        let user = &*errors as *const ErrorLog as *mut c_void;
        // SAFETY: raw is a live device; `user` points into a Box owned by the same
        // DeviceInner, released only after the device itself.
        unsafe { sys::rtcSetDeviceErrorFunction(raw, Some(record_error), user) };
        let memory = Box::<MemoryMonitor>::default();
        let user = &*memory as *const MemoryMonitor as *mut c_void;
        // SAFETY: as above, for the memory monitor's Box.
        unsafe { sys::rtcSetDeviceMemoryMonitorFunction(raw, Some(record_memory), user) };
        Ok(Device { inner: Arc::new(DeviceInner { raw, errors, memory }) })
    }

    /// What Embree holds for this device's scenes: their BVHs and geometry buffers.
    pub fn memory(&self) -> MemoryUse {
        let bytes = |counter: &AtomicI64| counter.load(Ordering::Relaxed).max(0) as u64;
        MemoryUse {
            current_bytes: bytes(&self.inner.memory.current),
            peak_bytes: bytes(&self.inner.memory.peak),
        }
    }

    pub(crate) fn raw(&self) -> sys::RTCDevice {
        self.inner.raw
    }

    /// Turns the error Embree recorded for this thread (if any) into a `Result`.
    pub(crate) fn check(&self, operation: &'static str) -> Result<(), EmbreeError> {
        // SAFETY: the device is live while self exists.
        let code = unsafe { sys::rtcGetDeviceError(self.inner.raw) };
        if code == sys::RTCError::RTC_ERROR_NONE {
            return Ok(());
        }
        let message = self
            .inner
            .errors
            .last_message
            .lock()
            .ok()
            .and_then(|mut last| last.take())
            .unwrap_or_else(|| "no message".to_string());
        Err(EmbreeError::Embree { operation, code: format!("{code:?}"), message })
    }
}

impl Drop for DeviceInner {
    fn drop(&mut self) {
        // SAFETY: this is the last handle; scenes hold a Device clone, so none is left.
        unsafe { sys::rtcReleaseDevice(self.raw) };
    }
}
