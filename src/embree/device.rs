//! The Embree device: created with a config string, its errors collected by a callback.

use std::ffi::{c_char, c_void, CStr, CString};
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
    // Boxed so that the address handed to Embree as the callback's user pointer never moves.
    errors: Box<ErrorLog>,
}

/// The latest message Embree reported through the error callback.
#[derive(Default)]
struct ErrorLog {
    last_message: Mutex<Option<String>>,
}

// SAFETY: an RTCDevice may be used from any thread (Embree's device functions are
// thread-safe), and the error log behind the callback's user pointer is a Mutex.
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
        Ok(Device { inner: Arc::new(DeviceInner { raw, errors }) })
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
