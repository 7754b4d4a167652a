//! Packaging of the FMU archive (FMI 2.0.x standard, section 2.3, "FMU distribution"): a
//! zip file holding `modelDescription.xml`, the shared library under
//! `binaries/linux64/<modelIdentifier>.so` and the default scenario as
//! `resources/default.toml`.
//!
//! One function, [`write_fmu`], used by both `cargo xtask fmu` (through the `squall-fmu`
//! binary of this crate) and the FMU test, so the two build the same archive. The zip is
//! written by hand with the standard library: entries stored (no compression, which every
//! zip reader takes; the FMI standard allows it), a fixed timestamp (1980-01-01 00:00, the
//! earliest DOS date) and fixed permissions, so the archive depends only on its inputs. The
//! layout is PKWARE's APPNOTE.TXT (local file headers, central directory, end of central
//! directory record); sizes above 4 GiB (zip64) are refused.

use super::description::{MODEL_IDENTIFIER, model_description_xml};
use std::io::{self, Write};
use std::path::Path;

/// The archive's entry names, in the order they are written.
pub fn entry_names() -> [String; 3] {
    [
        "modelDescription.xml".to_string(),
        format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
        "resources/default.toml".to_string(),
    ]
}

/// Write the FMU to `out` from the shared library at `library` (this crate's cdylib,
/// `libsquall_ffi.so`) and the text of the default scenario: written beside `out` and
/// renamed over it when complete, so a reader never sees half an archive. The parent
/// directory of `out` is created.
///
/// # Errors
/// The library cannot be read, `out` cannot be written, or an entry is larger than 4 GiB;
/// each message names the file.
pub fn write_fmu(library: &Path, default_scenario: &str, out: &Path) -> io::Result<()> {
    let named =
        |what: &str, path: &Path, e: io::Error| io::Error::new(e.kind(), format!("{what} {}: {e}", path.display()));
    let lib = std::fs::read(library).map_err(|e| named("cannot read the library", library, e))?;
    let [xml_name, lib_name, scenario_name] = entry_names();
    let xml = model_description_xml();
    let entries: [(&str, &[u8], u32); 3] = [
        (&xml_name, xml.as_bytes(), 0o100_644),
        (&lib_name, &lib, 0o100_755),
        (&scenario_name, default_scenario.as_bytes(), 0o100_644),
    ];
    let bytes = zip_stored(&entries)?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| named("cannot create", dir, e))?;
    }
    let mut partial = out.as_os_str().to_owned();
    partial.push(".partial");
    let partial = std::path::PathBuf::from(partial);
    let mut f = std::fs::File::create(&partial).map_err(|e| named("cannot create", &partial, e))?;
    f.write_all(&bytes).and_then(|()| f.sync_all()).map_err(|e| named("cannot write", &partial, e))?;
    std::fs::rename(&partial, out).map_err(|e| named("cannot rename the archive to", out, e))
}

/// DOS time and date fields of 1980-01-01 00:00:00.
const DOS_TIME: u16 = 0;
const DOS_DATE: u16 = (1 << 5) | 1;
/// "Version needed to extract": 2.0 (the value readers expect for stored entries too).
const VERSION_NEEDED: u16 = 20;
/// "Version made by": host 3 (Unix), so the external attributes carry the file mode.
const VERSION_MADE_BY: u16 = (3 << 8) | 20;

/// A zip archive of `(name, data, unix mode)` entries, stored.
fn zip_stored(entries: &[(&str, &[u8], u32)]) -> io::Result<Vec<u8>> {
    let too_big = |what: &str| {
        io::Error::new(io::ErrorKind::InvalidInput, format!("{what} is over 4 GiB (zip64 is not written)"))
    };
    let mut out = Vec::new();
    let mut central = Vec::new();
    for &(name, data, mode) in entries {
        let offset = u32::try_from(out.len()).map_err(|_| too_big("the archive"))?;
        let size = u32::try_from(data.len()).map_err(|_| too_big(name))?;
        let name_len = u16::try_from(name.len()).map_err(|_| too_big(name))?;
        let crc = crc32(data);
        // local file header
        put32(&mut out, 0x0403_4b50);
        for v in [VERSION_NEEDED, 0, 0, DOS_TIME, DOS_DATE] {
            put16(&mut out, v);
        }
        for v in [crc, size, size] {
            put32(&mut out, v);
        }
        put16(&mut out, name_len);
        put16(&mut out, 0);
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(data);
        // its central directory header
        put32(&mut central, 0x0201_4b50);
        for v in [VERSION_MADE_BY, VERSION_NEEDED, 0, 0, DOS_TIME, DOS_DATE] {
            put16(&mut central, v);
        }
        for v in [crc, size, size] {
            put32(&mut central, v);
        }
        for v in [name_len, 0, 0, 0, 0] {
            put16(&mut central, v);
        }
        put32(&mut central, mode << 16);
        put32(&mut central, offset);
        central.extend_from_slice(name.as_bytes());
    }
    let central_offset = u32::try_from(out.len()).map_err(|_| too_big("the archive"))?;
    let central_size = u32::try_from(central.len()).map_err(|_| too_big("the central directory"))?;
    let count = u16::try_from(entries.len()).map_err(|_| too_big("the entry count"))?;
    out.extend_from_slice(&central);
    // end of central directory record
    put32(&mut out, 0x0605_4b50);
    for v in [0, 0, count, count] {
        put16(&mut out, v);
    }
    put32(&mut out, central_size);
    put32(&mut out, central_offset);
    put16(&mut out, 0);
    Ok(out)
}

fn put16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// CRC-32 (ISO-HDLC, the zip checksum: reflected polynomial 0xEDB88320), bytewise with a
/// table built at compile time.
fn crc32(data: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut t = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    };
    !data.iter().fold(!0u32, |c, &b| TABLE[((c ^ u32::from(b)) & 0xff) as usize] ^ (c >> 8))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_is_the_zip_checksum() {
        // The check value of CRC-32/ISO-HDLC (the catalogue of parametrised CRC algorithms).
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    fn an_empty_archive_is_the_bare_end_record() {
        let z = zip_stored(&[]).unwrap();
        assert_eq!(z, [0x50, 0x4b, 0x05, 0x06, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
    }

    #[test]
    fn a_missing_library_is_an_error_naming_it() {
        let dir = std::env::temp_dir().join(format!("squall-ffi-package-{}", std::process::id()));
        let e = write_fmu(&dir.join("no-such-lib.so"), "", &dir.join("x.fmu")).unwrap_err();
        assert!(e.to_string().contains("no-such-lib.so"), "{e}");
        assert!(!dir.join("x.fmu").exists());
    }
}
