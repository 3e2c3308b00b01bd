//! The design in a link's fragment, for every arm: `#design=<URI-encoded JSON>` while the
//! compact JSON is short (a planar design stays readable in the address bar), and
//! `#z=<base64url of the deflated JSON>` past [`PLAIN_LIMIT`] bytes (a robot imported from
//! a URDF: its design JSON is a few kB, about a third of that deflated). Both forms are
//! read back; the browser glue (`web.rs`) only moves the strings.

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;
use percent_encoding::{percent_decode_str, utf8_percent_encode, AsciiSet, NON_ALPHANUMERIC};

/// The longest compact JSON written as `#design=` (bytes); longer designs are deflated.
pub const PLAIN_LIMIT: usize = 1500;

/// The most a deflated design may inflate to (bytes): a link is user data, and a small
/// one must not fill the memory.
const INFLATED_LIMIT: usize = 4 << 20;

/// What `encodeURIComponent` leaves as it is: letters, digits and `-_.!~*'()`.
const COMPONENT: &AsciiSet = &NON_ALPHANUMERIC
    .remove(b'-')
    .remove(b'_')
    .remove(b'.')
    .remove(b'!')
    .remove(b'~')
    .remove(b'*')
    .remove(b'\'')
    .remove(b'(')
    .remove(b')');

/// The fragment (with its `#`) that holds the design `json`: compacted, then plain or
/// deflated by its length.
#[must_use]
pub fn fragment_of(json: &str) -> String {
    let compact = serde_json::from_str::<serde_json::Value>(json)
        .map_or_else(|_| json.to_owned(), |v| v.to_string());
    if compact.len() <= PLAIN_LIMIT {
        format!("#design={}", utf8_percent_encode(&compact, COMPONENT))
    } else {
        format!("#z={}", pack(compact.as_bytes()))
    }
}

/// `bytes` deflated and written in base64url: what a `#z=` link holds, and how the browser
/// keeps uploaded meshes in its storage.
#[must_use]
pub fn pack(bytes: &[u8]) -> String {
    URL_SAFE_NO_PAD.encode(miniz_oxide::deflate::compress_to_vec(bytes, 9))
}

/// The bytes [`pack`] wrote, at most `limit` of them.
///
/// # Errors
/// Bad base64url, or a deflate stream that is broken or inflates past `limit`.
pub fn unpack(text: &str, limit: usize) -> Result<Vec<u8>, String> {
    let bytes = URL_SAFE_NO_PAD
        .decode(text.trim_end_matches('='))
        .map_err(|e| format!("is not base64url: {e}"))?;
    miniz_oxide::inflate::decompress_to_vec_with_limit(&bytes, limit).map_err(|e| {
        let mib = limit as f64 / f64::from(1u32 << 20);
        format!("does not inflate (cut short or over {mib} MiB): {e}")
    })
}

/// The design JSON a fragment holds: `None` for a fragment that holds none (empty,
/// `#preset=…`), `Some(Err(why))` for one that cannot be decoded.
///
/// # Errors
/// Inside the `Some`: bad URI encoding, bad base64, a deflate stream that is broken or
/// inflates past 4 MiB, or text that is not UTF-8.
pub fn design_of_fragment(hash: &str) -> Option<Result<String, String>> {
    let hash = hash.strip_prefix('#').unwrap_or(hash);
    if let Some(encoded) = hash.strip_prefix("design=") {
        return Some(
            percent_decode_str(encoded)
                .decode_utf8()
                .map(|s| s.into_owned())
                .map_err(|_| "the link's design is not valid URI encoding".to_owned()),
        );
    }
    let encoded = hash.strip_prefix("z=")?;
    Some(inflate(encoded))
}

fn inflate(encoded: &str) -> Result<String, String> {
    let json = unpack(encoded, INFLATED_LIMIT).map_err(|e| format!("the link's design {e}"))?;
    String::from_utf8(json).map_err(|_| "the link's design is not UTF-8 text".to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use opspace::model::{chain_preset, AnyDesign};

    #[test]
    fn a_planar_design_stays_plain_and_a_robot_is_deflated_both_read_back() {
        let planar = opspace::preset("khatib-burdick-1986-initial")
            .unwrap()
            .to_json();
        let link = fragment_of(&planar);
        assert!(link.starts_with("#design="), "{link}");
        let back = design_of_fragment(&link).unwrap().unwrap();
        assert_eq!(
            AnyDesign::from_json(&back).unwrap(),
            AnyDesign::from_json(&planar).unwrap()
        );
        for name in opspace::model::CHAIN_PRESET_NAMES {
            let json = chain_preset(name).unwrap().to_json();
            let link = fragment_of(&json);
            assert!(link.starts_with("#z="), "{name}");
            let back = design_of_fragment(&link).unwrap().unwrap();
            // Bit for bit: serde_json writes every f64 so that it reads back exactly.
            assert_eq!(
                AnyDesign::from_json(&back).unwrap(),
                AnyDesign::from_json(&json).unwrap(),
                "{name}"
            );
        }
    }

    #[test]
    fn the_pandas_link_is_a_few_kilobytes() {
        let json = chain_preset("franka-panda").unwrap().to_json();
        let link = fragment_of(&json);
        let compact = serde_json::from_str::<serde_json::Value>(&json)
            .unwrap()
            .to_string();
        // docs/ARCHITECTURE.md gives these sizes; a browser takes links far longer.
        assert!(link.len() < 4096, "{} bytes", link.len());
        assert!(
            link.len() * 2 < compact.len(),
            "{} of {}",
            link.len(),
            compact.len()
        );
    }

    #[test]
    fn broken_links_say_why_and_other_fragments_hold_no_design() {
        assert!(design_of_fragment("").is_none());
        assert!(design_of_fragment("#preset=ur5").is_none());
        for bad in ["#z=***", "#z=AAAA", "#design=%E0%A4%A"] {
            let why = design_of_fragment(bad).unwrap().unwrap_err();
            assert!(why.starts_with("the link's design"), "{bad}: {why}");
        }
        // A deflate bomb: 64 MiB of spaces in a few kB stops at the limit.
        let bomb = miniz_oxide::deflate::compress_to_vec(&vec![b' '; 64 << 20], 9);
        let link = format!("#z={}", URL_SAFE_NO_PAD.encode(bomb));
        assert!(design_of_fragment(&link).unwrap().is_err());
    }
}
