//! The resource location the importer names at instantiation, as a path:
//! FMI 2.0 gives a URI (fmuResourceLocation, FMI 2.0 2.1.6: "file:///C:/a/b"
//! or "file:/a/b", percent-encoded), FMI 3.0 a path (resourcePath, 2.3.1).

use std::path::PathBuf;

/// The folder of a `file:` URI (FMI 2.0 fmuResourceLocation): the scheme and
/// an empty or `localhost` authority dropped, `%XX` decoded. Other schemes
/// (an importer may give http URIs) are refused with the reason.
///
/// ```
/// use fmu_export::path_from_file_uri;
/// use std::path::Path;
///
/// let resources = path_from_file_uri("file:///tmp/my%20fmu/resources").unwrap();
/// assert_eq!(resources, Path::new("/tmp/my fmu/resources"));
/// assert_eq!(path_from_file_uri("file://localhost/r").unwrap(), Path::new("/r"));
/// assert_eq!(path_from_file_uri("file:/r").unwrap(), Path::new("/r"));
/// let refusal = path_from_file_uri("http://example.org/r").unwrap_err();
/// assert!(refusal.ends_with("is not a file: URI, so its files cannot be read"));
/// ```
pub fn path_from_file_uri(uri: &str) -> Result<PathBuf, String> {
    let Some(rest) = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
    else {
        return Err(format!(
            "fmuResourceLocation {uri:?} is not a file: URI, so its files cannot be read"
        ));
    };
    // file:///p and file://localhost/p name /p; file:/p does too.
    let path = if let Some(after) = rest.strip_prefix("//") {
        match after.find('/') {
            Some(0) => after,
            Some(i) if after[..i].eq_ignore_ascii_case("localhost") => &after[i..],
            _ => {
                return Err(format!(
                    "fmuResourceLocation {uri:?} names another host: only local files can be read"
                ));
            }
        }
    } else {
        rest
    };
    let decoded = percent_decode(path)
        .ok_or_else(|| format!("fmuResourceLocation {uri:?} has a malformed %-escape"))?;
    let decoded = String::from_utf8(decoded)
        .map_err(|_| format!("fmuResourceLocation {uri:?} does not decode to UTF-8"))?;
    // A Windows drive ("/C:/x") loses its leading slash.
    let bytes = decoded.as_bytes();
    let windows_drive = bytes.len() >= 3 && bytes[0] == b'/' && bytes[2] == b':';
    Ok(PathBuf::from(if windows_drive {
        &decoded[1..]
    } else {
        &decoded
    }))
}

fn percent_decode(text: &str) -> Option<Vec<u8>> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_become_paths_with_escapes_decoded() {
        let cases = [
            ("file:///tmp/a%20b/resources", "/tmp/a b/resources"),
            ("file:/tmp/x/resources/", "/tmp/x/resources/"),
            ("file://localhost/tmp/r", "/tmp/r"),
            ("file:///C:/fmu/resources", "C:/fmu/resources"),
            ("file:///t%C3%A9st", "/tést"),
        ];
        for (uri, path) in cases {
            assert_eq!(path_from_file_uri(uri), Ok(PathBuf::from(path)), "{uri}");
        }
    }

    #[test]
    fn other_schemes_hosts_and_bad_escapes_are_refused_with_the_uri() {
        for uri in [
            "http://x/r",
            "file://server/share",
            "file:///a%2",
            "file:///a%zz",
        ] {
            let e = path_from_file_uri(uri).unwrap_err();
            assert!(e.contains(uri), "{e}");
        }
    }
}
