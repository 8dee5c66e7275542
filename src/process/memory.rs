//! Refusing sizes that cannot fit: an allocation beyond the machine's memory would otherwise
//! grow until the process is killed.

/// Bytes of memory available now (MemAvailable in /proc/meminfo), if the system says.
fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// The process's peak resident memory so far (VmHWM in /proc/self/status), if the system says.
pub fn peak_resident_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// A size refused before it is allocated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} needs about {} of memory, more than the {} available", human(*.needed), human(*.available))]
pub struct TooLarge {
    pub what: String,
    pub needed: f64,
    pub available: f64,
}

/// Ok when `bytes` fit in the available memory; else which thing did not, and both sizes.
pub fn check_fits(bytes: f64, what: &str) -> Result<(), TooLarge> {
    match available_bytes() {
        Some(available) if bytes > available as f64 => {
            Err(TooLarge { what: what.to_string(), needed: bytes, available: available as f64 })
        }
        _ => Ok(()),
    }
}

fn human(bytes: f64) -> String {
    let units = ["bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let exponent = ((bytes.max(1.0).log2() / 10.0).floor() as usize).min(units.len() - 1);
    format!("{:.1} {}", bytes / 1024f64.powi(exponent as i32), units[exponent])
}
