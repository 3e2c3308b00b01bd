//! A screen of XML text before the URDF parser sees it: one linear pass that bounds what the
//! parser will be asked to build.
//!
//! urdf-rs builds a tree of the whole document (about 620 bytes for each element) and
//! deserializes it recursively, so a few thousand nested elements overflow the stack and
//! a few million empty ones need gigabytes. The screen refuses, before any of that, text
//! that nests deeper than [`MAX_DEPTH`], holds more than [`MAX_ELEMENTS`] elements, closes
//! an element it did not open, ends with elements open, or carries anything but comments
//! after its root element. It also reads every `quat_xyzw` the parser would otherwise turn
//! into the identity (a NaN) or ignore (a URDF of version 1.0).
//!
//! Its errors name the line and column (1-based, columns in characters).

use crate::error::DesignError;

/// The deepest nesting accepted: a URDF needs 5 levels (robot, link, visual, geometry,
/// mesh), Gazebo plugins a few more.
pub const MAX_DEPTH: usize = 64;

/// The most elements accepted: the Panda's URDF has 165, a humanoid's a few thousand.
pub const MAX_ELEMENTS: usize = 500_000;

/// What the screen learnt of the document.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Screened {
    /// Elements in the document.
    pub elements: usize,
    /// Its deepest nesting.
    pub depth: usize,
}

/// "line L, column C" of the byte offset `at`.
fn place(text: &str, at: usize) -> String {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}")
}

/// A parse error at `at`. The message quotes the document, so its control characters are
/// escaped: a message is one line.
fn refuse(text: &str, at: usize, message: impl std::fmt::Display) -> DesignError {
    DesignError::Parse {
        field: "urdf".into(),
        message: format!(
            "{}: {}",
            place(text, at),
            crate::error::one_line(&message.to_string())
        ),
    }
}

/// At most 60 characters of the document's `text`, for a message.
fn short(text: &str) -> String {
    match text.char_indices().nth(60) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text.to_owned(),
    }
}

/// The end (exclusive) of `close` searched from `from`, or an error naming what is unclosed.
fn skip_to(
    text: &str,
    from: usize,
    close: &str,
    what: &str,
    at: usize,
) -> Result<usize, DesignError> {
    text[from..]
        .find(close)
        .map(|i| from + i + close.len())
        .ok_or_else(|| refuse(text, at, format!("{what} is never closed with {close:?}")))
}

struct Open<'a> {
    name: &'a str,
    at: usize,
    /// The `name` attribute of a `joint` or `link`, for messages.
    named: Option<&'a str>,
}

/// A start tag's attributes, (name, value) pairs.
type Attributes<'a> = Vec<(&'a str, &'a str)>;

/// The attributes of a start tag `<name a="…" b='…'>` from just after its name: their
/// (name, value) pairs, the end of the tag (exclusive) and whether it closes itself.
fn attributes(
    text: &str,
    mut i: usize,
    tag_at: usize,
) -> Result<(Attributes<'_>, usize, bool), DesignError> {
    let b = text.as_bytes();
    let mut found = Vec::new();
    loop {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        match b.get(i) {
            None => return Err(refuse(text, tag_at, "a tag is never closed with '>'")),
            Some(b'>') => return Ok((found, i + 1, false)),
            Some(b'/') if b.get(i + 1) == Some(&b'>') => return Ok((found, i + 2, true)),
            _ => {}
        }
        let start = i;
        while i < b.len() && !(b[i].is_ascii_whitespace() || matches!(b[i], b'=' | b'>' | b'/')) {
            i += 1;
        }
        let name = &text[start..i];
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if name.is_empty() || b.get(i) != Some(&b'=') {
            return Err(refuse(
                text,
                start,
                "malformed attribute in a tag (expected name=\"value\")",
            ));
        }
        i += 1;
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        let Some(&quote @ (b'"' | b'\'')) = b.get(i) else {
            return Err(refuse(
                text,
                i,
                format!("the value of attribute {name:?} is not quoted"),
            ));
        };
        let value_at = i + 1;
        let Some(len) = b[value_at..].iter().position(|&c| c == quote) else {
            return Err(refuse(
                text,
                i,
                format!("the value of attribute {name:?} is never closed"),
            ));
        };
        found.push((name, &text[value_at..value_at + len]));
        i = value_at + len + 1;
    }
}

fn is_name_byte(c: u8) -> bool {
    !(c.is_ascii_whitespace() || matches!(c, b'>' | b'/' | b'<' | b'=' | b'"' | b'\''))
}

/// Screens `text` as described in the module's documentation.
///
/// # Errors
/// [`DesignError::Parse`] (field `urdf`) naming the line and column of the first fault.
pub fn screen(text: &str) -> Result<Screened, DesignError> {
    let b = text.as_bytes();
    // A byte-order mark is no text before the root.
    let mut i = if text.starts_with('\u{feff}') { 3 } else { 0 };
    let mut stack: Vec<Open<'_>> = Vec::new();
    let (mut elements, mut depth, mut root_closed) = (0usize, 0usize, false);
    let mut version_1_0 = true;
    while i < b.len() {
        if b[i] != b'<' {
            if stack.is_empty() && !b[i].is_ascii_whitespace() {
                let what = if root_closed {
                    "text after the root element's end"
                } else {
                    "text before the root element"
                };
                // The byte offset of a character boundary, for the column.
                let at = (0..=i)
                    .rev()
                    .find(|&k| text.is_char_boundary(k))
                    .unwrap_or(0);
                return Err(refuse(text, at, what));
            }
            if stack.is_empty() {
                i += 1;
            } else {
                // Text inside an element: skip to the next tag.
                i = text[i..].find('<').map_or(b.len(), |k| i + k);
            }
            continue;
        }
        let rest = &text[i..];
        if rest.starts_with("<!--") {
            i = skip_to(text, i + 4, "-->", "a comment", i)?;
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to(text, i + 9, "]]>", "a CDATA section", i)?;
        } else if rest.starts_with("<?") {
            i = skip_to(text, i + 2, "?>", "a processing instruction", i)?;
        } else if rest.starts_with("<!") {
            // A document type declaration, possibly with an internal subset in brackets.
            let mut k = i + 2;
            let mut brackets = 0usize;
            loop {
                match b.get(k) {
                    None => return Err(refuse(text, i, "a declaration is never closed with '>'")),
                    Some(b'[') => brackets += 1,
                    Some(b']') => brackets = brackets.saturating_sub(1),
                    Some(b'>') if brackets == 0 => break,
                    _ => {}
                }
                k += 1;
            }
            i = k + 1;
        } else if rest.starts_with("</") {
            let start = i + 2;
            let mut k = start;
            while k < b.len() && is_name_byte(b[k]) {
                k += 1;
            }
            let name = &text[start..k];
            let Some(open) = stack.pop() else {
                return Err(refuse(
                    text,
                    i,
                    format!("</{name}> closes an element that was never opened"),
                ));
            };
            if open.name != name {
                return Err(refuse(
                    text,
                    i,
                    format!(
                        "</{name}> closes <{}> (opened at {}): the elements are not properly nested",
                        open.name,
                        place(text, open.at)
                    ),
                ));
            }
            i = skip_to(text, k, ">", "an end tag", i)?;
            if stack.is_empty() {
                root_closed = true;
            }
        } else {
            let start = i + 1;
            let mut k = start;
            while k < b.len() && is_name_byte(b[k]) {
                k += 1;
            }
            let name = &text[start..k];
            if name.is_empty() {
                return Err(refuse(text, i, "'<' that starts no tag"));
            }
            if root_closed && stack.is_empty() {
                return Err(refuse(
                    text,
                    i,
                    format!(
                        "<{name}> after the root element's end: a document has one root element"
                    ),
                ));
            }
            elements += 1;
            if elements > MAX_ELEMENTS {
                return Err(refuse(
                    text,
                    i,
                    format!("more than {MAX_ELEMENTS} elements: too many for a robot description"),
                ));
            }
            let (attrs, end, closes_itself) = attributes(text, k, i)?;
            let attr = |n: &str| attrs.iter().find(|(a, _)| *a == n).map(|(_, v)| *v);
            if stack.is_empty() {
                if let Some(v) = attr("version") {
                    version_1_0 = v.trim() == "1.0";
                }
            }
            if let Some((name, value)) = attrs.iter().find(|(a, v)| reserved_namespace(a, v)) {
                return Err(refuse(
                    text,
                    i,
                    format!(
                        "{}=\"{}\" declares a reserved namespace (the prefix xmlns and the xmlns and xml namespaces cannot be bound)",
                        short(name),
                        short(value)
                    ),
                ));
            }
            if let Some(quat) = attr("quat_xyzw") {
                check_quaternion(text, i, &stack, name, quat, version_1_0)?;
            }
            i = end;
            if !closes_itself {
                let named = matches!(name, "joint" | "link")
                    .then(|| attr("name"))
                    .flatten();
                stack.push(Open {
                    name,
                    at: start - 1,
                    named,
                });
                depth = depth.max(stack.len());
                if stack.len() > MAX_DEPTH {
                    return Err(refuse(
                        text,
                        start - 1,
                        format!(
                            "elements nest deeper than {MAX_DEPTH} levels (a URDF needs about 6)"
                        ),
                    ));
                }
            } else {
                depth = depth.max(stack.len() + 1);
                root_closed |= stack.is_empty();
            }
        }
    }
    if let Some(open) = stack.last() {
        return Err(refuse(
            text,
            open.at,
            format!(
                "<{}> is never closed (the text ends with {} elements open)",
                open.name,
                stack.len()
            ),
        ));
    }
    if !root_closed {
        return Err(refuse(text, text.len(), "no root element"));
    }
    Ok(Screened { elements, depth })
}

/// A namespace declaration the Namespaces in XML recommendation forbids (§3): the prefix
/// `xmlns` declared, or a prefix bound to the `xmlns` or `xml` namespace's name. urdf-rs's
/// XML layer (RustyXML) accepts `xmlns:xmlns` and then panics writing the element back.
fn reserved_namespace(name: &str, value: &str) -> bool {
    const XMLNS: &str = "http://www.w3.org/2000/xmlns/";
    const XML: &str = "http://www.w3.org/XML/1998/namespace";
    let Some(prefix) = name.strip_prefix("xmlns:") else {
        return name == "xmlns" && (value == XMLNS || value == XML);
    };
    prefix == "xmlns" || value == XMLNS || (value == XML && prefix != "xml")
}

/// A `quat_xyzw` the parser would read wrongly: not four finite numbers of non-zero norm,
/// or in a URDF of version 1.0, where urdf-rs (like urdfdom) ignores it.
fn check_quaternion(
    text: &str,
    at: usize,
    stack: &[Open<'_>],
    element: &str,
    quat: &str,
    version_1_0: bool,
) -> Result<(), DesignError> {
    let owner = stack
        .iter()
        .rev()
        .find_map(|o| o.named.map(|n| format!("{} {n:?}", o.name)))
        .unwrap_or_else(|| "the robot".to_owned());
    let values: Vec<f64> = quat
        .split_whitespace()
        .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
        .collect();
    let norm = values.iter().map(|v| v * v).sum::<f64>().sqrt();
    if values.len() != 4
        || !values.iter().all(|v| v.is_finite())
        || norm.partial_cmp(&1e-9) != Some(std::cmp::Ordering::Greater)
    {
        return Err(refuse(
            text,
            at,
            format!("{owner}: <{element} quat_xyzw={quat:?}> is not a rotation (four finite numbers x y z w, not all zero)"),
        ));
    }
    if version_1_0 {
        return Err(refuse(
            text,
            at,
            format!("{owner}: <{element} quat_xyzw=…> is ignored in a URDF of version 1.0 (urdfdom ignores it too): write rpy, or <robot version=\"1.1\">"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(text: &str) -> String {
        screen(text).expect_err(text).to_string()
    }

    #[test]
    fn the_robots_pass_with_their_counts() {
        let panda = include_str!("../../../../assets/robots/panda/panda.urdf");
        let got = screen(panda).unwrap();
        assert!(
            got.elements > 100 && got.depth >= 5 && got.depth < 10,
            "{got:?}"
        );
        let tricky = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot>\n<!-- a > b -->\n<robot name=\"r\" a='x>y' b=\"</no>\"><![CDATA[<x>]]><link name=\"l\"/>text</robot>\n<!-- end -->\n";
        assert_eq!(
            screen(tricky).unwrap(),
            Screened {
                elements: 2,
                depth: 2
            }
        );
        assert!(screen("\u{feff}<robot/>").is_ok());
    }

    #[test]
    fn deep_nesting_many_elements_and_bad_nesting_are_refused_with_their_place() {
        let deep = format!(
            "<robot>{}{}</robot>",
            "<a>".repeat(20_000),
            "</a>".repeat(20_000)
        );
        let m = message(&deep);
        assert!(
            m.contains("line 1, column") && m.contains("deeper than 64"),
            "{m}"
        );
        let many = format!("<robot>{}</robot>", "<a/>".repeat(MAX_ELEMENTS + 1));
        assert!(message(&many).contains("more than 500000 elements"));
        let m = message("<robot>\n  <link name=\"a\">\n  </joint>\n</robot>");
        assert!(
            m.contains("line 3, column 3")
                && m.contains("closes <link> (opened at line 2, column 3)"),
            "{m}"
        );
        let unclosed = format!("<robot>{}", "<a>".repeat(50));
        assert!(message(&unclosed).contains("never closed (the text ends with 51 elements open)"));
        assert!(message("<robot/>\n<robot/>").contains("line 2, column 1: <robot> after the root"));
        assert!(message("<robot/>\nsurplus").contains("line 2, column 1: text after the root"));
        assert!(message("<robot a=b/>").contains("not quoted"));
        assert!(message("<!-- open").contains("never closed"));
        assert!(message("").contains("no root element"));
    }

    #[test]
    fn reserved_namespace_declarations_are_refused() {
        // Found by the fuzzer: `xmlns:xmlns` made urdf-rs's XML layer panic.
        for decl in [
            r#"xmlns:xmlns="http://x""#,
            r#"xmlns:a="http://www.w3.org/2000/xmlns/""#,
            r#"xmlns:a="http://www.w3.org/XML/1998/namespace""#,
            r#"xmlns="http://www.w3.org/2000/xmlns/""#,
        ] {
            let m = message(&format!(
                "<robot name=\"r\" {decl}><link name=\"l\"/></robot>"
            ));
            assert!(m.contains("declares a reserved namespace"), "{decl}: {m}");
        }
        assert!(screen(
            r#"<robot xmlns:xacro="http://wiki.ros.org/xacro"><link name="l"/></robot>"#
        )
        .is_ok());
        // Found by the fuzzer next: the value quoted as it was, newlines and all.
        let m = message("<robot xmlns:xmlns=\"a\nb\rc\"/>");
        assert!(
            !m.contains('\n') && !m.contains('\r') && m.contains("a\\nb\\rc"),
            "{m}"
        );
    }

    #[test]
    fn quaternions_are_read_or_refused_by_their_owner() {
        let robot = |version: &str, quat: &str| {
            format!("<robot name=\"r\" {version}><joint name=\"j1\"><origin quat_xyzw=\"{quat}\"/></joint></robot>")
        };
        assert!(screen(&robot("version=\"1.1\"", "0 0 0.7071 0.7071")).is_ok());
        let m = message(&robot("version=\"1.1\"", "nan 0 0 1"));
        assert!(
            m.contains("joint \"j1\": <origin quat_xyzw=\"nan 0 0 1\"> is not a rotation"),
            "{m}"
        );
        assert!(message(&robot("version=\"1.1\"", "0 0 0 0")).contains("not a rotation"));
        assert!(message(&robot("version=\"1.1\"", "0 0 1")).contains("not a rotation"));
        assert!(message(&robot("", "0 0 0 1")).contains("ignored in a URDF of version 1.0"));
    }
}
