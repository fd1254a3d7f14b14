//! Serialized model states: the model's 8-byte magic, a format version, the interface GUID, then
//! the postcard encoding of the state (pointer-free, f64 as its 8 bytes, so a state read back is
//! bit-identical). Version-neutral: the instance frames its `Saved` with it, for FMI 2.0 and 3.0 alike.

use serde::{de::DeserializeOwned, Serialize};

pub const FORMAT_VERSION: u32 = 1;

pub fn encode<T: Serialize>(magic: &[u8; 8], guid: &str, value: &T) -> Result<Vec<u8>, String> {
    let mut bytes = magic.to_vec();
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    bytes.extend_from_slice(guid.as_bytes());
    bytes.extend(postcard::to_stdvec(value).map_err(|e| e.to_string())?);
    Ok(bytes)
}

/// The state in `bytes`, refused when it is another model's (magic), another format, another
/// interface (GUID), truncated, or has bytes after its end. `model` names the model in messages.
pub fn decode<T: DeserializeOwned>(magic: &[u8; 8], guid: &str, model: &str, bytes: &[u8]) -> Result<T, String> {
    let rest = bytes.strip_prefix(magic.as_slice()).ok_or_else(|| format!("not a serialized {model} FMU state (bad magic)"))?;
    let (ver, rest) = rest.split_at_checked(4).ok_or("truncated FMU state")?;
    let ver = u32::from_le_bytes(ver.try_into().expect("4 bytes"));
    if ver != FORMAT_VERSION {
        return Err(format!("FMU state format version {ver}; this FMU reads version {FORMAT_VERSION}"));
    }
    let (len, rest) = rest.split_at_checked(4).ok_or("truncated FMU state")?;
    let len = u32::from_le_bytes(len.try_into().expect("4 bytes")) as usize;
    let (g, rest) = rest.split_at_checked(len).ok_or("truncated FMU state")?;
    if g != guid.as_bytes() {
        return Err("FMU state was saved by an FMU with another interface (GUID differs)".into());
    }
    let (value, junk): (T, &[u8]) = postcard::take_from_bytes(rest).map_err(|e| format!("corrupt FMU state: {e}"))?;
    if !junk.is_empty() {
        return Err(format!("corrupt FMU state: {} bytes after its end", junk.len()));
    }
    Ok(value)
}
