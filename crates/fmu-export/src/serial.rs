//! The byte format of a serialized FMU state.
//!
//! ```text
//! offset  size  content
//! 0       8     magic  b"TDFMUST\0"
//! 8       4     format version, u32 little endian
//! 12      4     GUID length g, u32 little endian
//! 16      g     GUID, UTF-8
//! 16+g    8     payload length p, u64 little endian
//! 24+g    p     payload: postcard encoding of the state
//! 24+g+p  8     FNV-1a 64 checksum of the payload, u64 little endian
//! ```
//! Bytes from another FMU (other GUID), another format version, truncated or altered bytes are
//! all rejected with a message that says what was expected and what was found.

pub const MAGIC: [u8; 8] = *b"TDFMUST\0";
/// Raised whenever a model's payload changes layout, so that an older state is refused
/// ("unsupported FMU state format version") instead of misread. 2: RotorTdb's plant saves
/// what evolves, not its derived constants. 3: RotorTdb's variables gain the output
/// `steps_in_communication_step`.
pub const FORMAT_VERSION: u32 = 3;

/// FNV-1a, 64 bit: cheap, and enough to catch truncation and accidental corruption.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Wraps `payload` in the envelope.
pub fn seal(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(32 + guid.len() + payload.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv1a(payload).to_le_bytes());
    out
}

fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!(
            "the serialized FMU state is truncated: expected {n} more bytes for the {what}, found {}",
            bytes.len()
        ));
    }
    let (head, tail) = bytes.split_at(n);
    *bytes = tail;
    Ok(head)
}

/// Checks the envelope and returns the payload.
pub fn open<'a>(guid: &str, mut bytes: &'a [u8]) -> Result<&'a [u8], String> {
    let total = bytes.len();
    let magic = take(&mut bytes, 8, "format marker")?;
    if magic != MAGIC {
        return Err(format!(
            "these {total} bytes are not a serialized FMU state of this FMU (format marker {magic:02x?}, expected {MAGIC:02x?})"
        ));
    }
    let version = u32::from_le_bytes(take(&mut bytes, 4, "format version")?.try_into().unwrap());
    if version != FORMAT_VERSION {
        return Err(format!(
            "unsupported FMU state format version {version}, expected {FORMAT_VERSION}"
        ));
    }
    let glen = u32::from_le_bytes(take(&mut bytes, 4, "GUID length")?.try_into().unwrap()) as usize;
    let found = take(&mut bytes, glen, "GUID")?;
    if found != guid.as_bytes() {
        return Err(format!(
            "the FMU state belongs to another FMU: GUID {:?}, expected {guid:?}",
            String::from_utf8_lossy(found)
        ));
    }
    let plen = u64::from_le_bytes(take(&mut bytes, 8, "payload length")?.try_into().unwrap());
    let plen = usize::try_from(plen)
        .map_err(|_| format!("payload length {plen} does not fit this machine"))?;
    let payload = take(&mut bytes, plen, "payload")?;
    let sum = u64::from_le_bytes(take(&mut bytes, 8, "checksum")?.try_into().unwrap());
    if !bytes.is_empty() {
        return Err(format!(
            "{} unexpected bytes after the end of the serialized FMU state",
            bytes.len()
        ));
    }
    let actual = fnv1a(payload);
    if sum != actual {
        return Err(format!(
            "the serialized FMU state is corrupted: checksum {actual:#018x}, expected {sum:#018x}"
        ));
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let b = seal("{abc}", b"hello");
        assert_eq!(open("{abc}", &b).unwrap(), b"hello");
    }

    #[test]
    fn rejects_everything_else() {
        let b = seal("{abc}", b"hello");
        assert!(open("{xyz}", &b).unwrap_err().contains("another FMU"));
        for n in 0..b.len() {
            assert!(
                open("{abc}", &b[..n]).is_err(),
                "prefix of {n} bytes accepted"
            );
        }
        let mut flipped = b.clone();
        let last_payload = b.len() - 9;
        flipped[last_payload] ^= 1;
        assert!(open("{abc}", &flipped).unwrap_err().contains("corrupted"));
        let mut longer = b.clone();
        longer.push(0);
        assert!(
            open("{abc}", &longer)
                .unwrap_err()
                .contains("unexpected bytes")
        );
        assert!(open("{abc}", b"garbage garbage garbage").is_err());
        let mut older = b;
        older[8..12].copy_from_slice(&(FORMAT_VERSION - 1).to_le_bytes());
        assert!(open("{abc}", &older).unwrap_err().contains("version"));
    }
}
