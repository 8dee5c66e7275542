//! Refusing sizes that cannot fit: an allocation beyond the machine's memory would otherwise
//! grow until the process is killed.

/// Bytes of memory available now: the machine's (MemAvailable in /proc/meminfo), or less when
/// `ulimit -v` leaves the process less address space than that.
fn available_bytes() -> Option<u64> {
    let machine = machine_available_bytes();
    let process = address_space_left();
    match (machine, process) {
        (Some(machine), Some(process)) => Some(machine.min(process)),
        _ => machine.or(process),
    }
}

fn machine_available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// The soft address-space limit (`ulimit -v`) less the address space in use (VmSize).
fn address_space_left() -> Option<u64> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits.lines().find(|l| l.starts_with("Max address space"))?;
    let limit: u64 = line["Max address space".len()..].split_whitespace().next()?.parse().ok()?;
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmSize:"))?;
    let used_kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(limit.saturating_sub(used_kib * 1024))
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
