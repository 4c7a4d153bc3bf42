//! `-` as a file name, so that commands compose in pipes: a mesh read from standard input
//! (`--mesh -`), a mesh or a matrix written to standard output (`--out -`).
//!
//! - **Input.** `--format obj|ply|off|mesh` names the format; without it the content is
//!   sniffed ([`MeshFormat::sniff`]: `ply`, an `OFF` header, `MeshVersionFormatted` or
//!   `Dimension`, else OBJ). With a file name, `--format` overrides the extension.
//! - **Output.** `--out -` needs `--out-format` where a command can write several formats (a
//!   pipe has no extension to go by; no default, so that attributes a format cannot hold are
//!   never dropped silently); outputs with one format (`ricci`'s OBJ layout, `crossfield
//!   --lines` in OBJ, the PLY of `segment --mesh` and `features`) write that one. The bytes are held until the command has
//!   succeeded and then written whole ([`flush`]): a failing command writes nothing to
//!   standard output, as it leaves no file half-written.
//! - **One stream.** Standard output carries one thing: at most one output may be `-`, and
//!   `--json` with an output `-` is a usage error (exit 2). While standard output carries
//!   data, the text report of a command goes to standard error ([`say!`](crate::say)), like
//!   progress and notes.

use clap::ValueEnum;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use stokes_complex::io::{IoError, MeshData, MeshFormat, write_atomic};

/// The name that means standard input or standard output.
pub const DASH: &str = "-";

/// How standard input and output are named in messages and reports.
pub const STDIN_NAME: &str = "standard input";
/// See [`STDIN_NAME`].
pub const STDOUT_NAME: &str = "standard output";

/// Whether `path` is `-`.
pub fn is_dash(path: &Path) -> bool {
    path.as_os_str() == DASH
}

/// A mesh format named on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MeshFormatArg {
    /// Wavefront OBJ.
    Obj,
    /// Stanford PLY (written binary little-endian).
    Ply,
    /// Geomview OFF.
    Off,
    /// MEDIT / INRIA .mesh (ascii).
    Mesh,
}

impl From<MeshFormatArg> for MeshFormat {
    fn from(f: MeshFormatArg) -> Self {
        match f {
            MeshFormatArg::Obj => MeshFormat::Obj,
            MeshFormatArg::Ply => MeshFormat::Ply,
            MeshFormatArg::Off => MeshFormat::Off,
            MeshFormatArg::Mesh => MeshFormat::Medit,
        }
    }
}

fn stdin_err(source: std::io::Error) -> IoError {
    IoError::Io {
        path: PathBuf::from(STDIN_NAME),
        source,
    }
}

/// Reads a mesh from `path`, or from standard input when `path` is `-`, in `format` (by
/// default the extension, or the sniffed content for `-`); returns it with the name to
/// report ("standard input" for `-`).
///
/// # Errors
/// [`IoError::Io`] naming the file (or standard input), [`IoError::UnsupportedFormat`] for a
/// file without `--format` and without a mesh extension, and the reader's errors.
pub fn read_mesh(
    path: &Path,
    format: Option<MeshFormatArg>,
) -> Result<(MeshData, String), IoError> {
    if is_dash(path) {
        let mut bytes = Vec::new();
        std::io::stdin()
            .lock()
            .read_to_end(&mut bytes)
            .map_err(stdin_err)?;
        let f = format.map_or_else(|| MeshFormat::sniff(&bytes), MeshFormat::from);
        return Ok((f.read(&bytes)?, STDIN_NAME.to_string()));
    }
    let name = path.display().to_string();
    let mesh = match format {
        None => stokes_complex::io::read_mesh(path)?,
        Some(f) => {
            let bytes = std::fs::read(path).map_err(|source| IoError::Io {
                path: path.to_path_buf(),
                source,
            })?;
            MeshFormat::from(f).read(&bytes)?
        }
    };
    Ok((mesh, name))
}

/// Reads a text file (a form, weights, a mask).
///
/// # Errors
/// [`IoError::Io`] naming the file, also for content that is not UTF-8.
pub fn read_text(path: &Path) -> Result<String, IoError> {
    std::fs::read_to_string(path).map_err(|source| IoError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Whether standard output has been given to an output (`-`).
static CLAIMED: AtomicBool = AtomicBool::new(false);

/// The bytes for standard output, written by [`flush`] once the command has succeeded.
static PENDING: Mutex<Vec<u8>> = Mutex::new(Vec::new());

/// Whether standard output carries a command's data (some output is `-`): reports then go to
/// standard error.
pub fn carries_data() -> bool {
    CLAIMED.load(Ordering::Relaxed)
}

/// Gives standard output to the output `option` (written `-`).
///
/// # Errors
/// A usage error when `json` (the JSON report would share the stream) or when another output
/// already has standard output.
pub fn claim(option: &str, json: bool) -> crate::CliResult<()> {
    if json {
        return Err(crate::exit::Usage(format!(
            "{option} - writes to standard output, which --json needs for its report: \
             give {option} a file name or leave out --json"
        ))
        .into());
    }
    if CLAIMED.swap(true, Ordering::Relaxed) {
        return Err(crate::exit::Usage(format!(
            "{option} -: standard output already carries another output; only one can be -"
        ))
        .into());
    }
    Ok(())
}

/// Writes through `f` to the file `path`, atomically ([`write_atomic`]), or, when `path` is
/// `-` (already [`claim`]ed), into the buffer for standard output.
///
/// # Errors
/// `f`'s error, [`IoError::Io`] naming the file.
pub fn write_to(
    path: &Path,
    f: impl FnOnce(&mut dyn Write) -> Result<(), IoError>,
) -> Result<(), IoError> {
    if !is_dash(path) {
        return write_atomic(path, f);
    }
    let mut buf = Vec::new();
    f(&mut buf)?;
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .extend_from_slice(&buf);
    Ok(())
}

/// Writes what [`write_to`] held for standard output, whole, and flushes.
///
/// # Errors
/// [`IoError::Io`] naming standard output (a closed pipe, a full disk).
pub fn flush() -> Result<(), IoError> {
    let bytes = std::mem::take(&mut *PENDING.lock().unwrap_or_else(|e| e.into_inner()));
    if bytes.is_empty() {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    out.write_all(&bytes)
        .and_then(|()| out.flush())
        .map_err(|source| IoError::Io {
            path: PathBuf::from(STDOUT_NAME),
            source,
        })
}

/// A mesh output (`--out FILE` or `--out -`) and its format, checked before any work is
/// done.
#[derive(Debug, Clone)]
pub struct MeshOut {
    path: PathBuf,
    format: MeshFormat,
}

impl MeshOut {
    /// The output `path` of the option `option`, in `format` (by default the extension's);
    /// `-` claims standard output ([`claim`]) and needs `format`.
    ///
    /// # Errors
    /// A usage error for `-` without a format or with `json`; [`IoError::UnsupportedFormat`]
    /// for a file without `format` and without a mesh extension; an error naming a directory
    /// that does not exist.
    pub fn new(
        option: &str,
        path: &Path,
        format: Option<MeshFormatArg>,
        json: bool,
    ) -> crate::CliResult<Self> {
        let format = if is_dash(path) {
            let Some(f) = format else {
                return Err(crate::exit::Usage(format!(
                    "{option} - needs --out-format obj|ply|off|mesh (standard output has no extension)"
                ))
                .into());
            };
            claim(option, json)?;
            f.into()
        } else {
            crate::mesh_denoise::check_dir(path)?;
            match format {
                Some(f) => f.into(),
                None => MeshFormat::from_path(path)?,
            }
        };
        Ok(MeshOut {
            path: path.to_path_buf(),
            format,
        })
    }

    /// An output with one possible format, PLY (the one that holds colours and named
    /// properties): a file must end in `.ply`; `-` claims standard output ([`claim`]).
    ///
    /// # Errors
    /// A usage error for `-` with `json`; an error for a file name without the `.ply`
    /// extension or in a directory that does not exist.
    pub fn ply(option: &str, path: &Path, json: bool) -> crate::CliResult<Self> {
        if is_dash(path) {
            claim(option, json)?;
        } else {
            crate::mesh_denoise::check_ext(path, "ply")?;
        }
        Ok(MeshOut {
            path: path.to_path_buf(),
            format: MeshFormat::Ply,
        })
    }

    /// The format written.
    pub fn format(&self) -> MeshFormat {
        self.format
    }

    /// Whether this is standard output.
    pub fn is_stdout(&self) -> bool {
        is_dash(&self.path)
    }

    /// The name to report: the path, or "standard output".
    pub fn name(&self) -> String {
        if self.is_stdout() {
            STDOUT_NAME.to_string()
        } else {
            self.path.display().to_string()
        }
    }

    /// Writes `mesh` (validated first; PLY binary little-endian).
    ///
    /// # Errors
    /// The refusals of [`MeshData::validate`] and of the format's writer, [`IoError::Io`].
    pub fn write(&self, mesh: &MeshData) -> Result<(), IoError> {
        mesh.validate()?;
        write_to(&self.path, |w| self.format.write(w, mesh))
    }

    /// Writes `mesh` as PLY ascii when the format is PLY, otherwise as [`write`](Self::write).
    ///
    /// # Errors
    /// As [`write`](Self::write).
    pub fn write_ascii(&self, mesh: &MeshData) -> Result<(), IoError> {
        if self.format != MeshFormat::Ply {
            return self.write(mesh);
        }
        mesh.validate()?;
        write_to(&self.path, |w| {
            stokes_complex::io::ply::write(w, mesh, stokes_complex::io::PlyFormat::Ascii)
        })
    }
}

/// Prints a line of a command's text report: on standard output, or on standard error (as a
/// note, silenced by `--quiet`) while standard output carries data.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {
        if $crate::stdio::carries_data() {
            $crate::note!($($arg)*);
        } else {
            println!($($arg)*);
        }
    };
}
