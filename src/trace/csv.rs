//! `trace.csv` and `summary.json`, written atomically (temp file + rename) so
//! that a failed run leaves nothing half-written.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::{Sample, Summary, Trace};
use crate::error::OutputError;

/// The contract columns first (issue #2), then the energy columns.
pub const COLUMNS: [&str; 19] = [
    "t_s",
    "tau",
    "theta_rad",
    "theta_dot_rad_s",
    "x_m",
    "x_dot_m_s",
    "X",
    "mode",
    "normal_force_n",
    "friction_force_n",
    "torque_nm",
    "power_w",
    "kinetic_energy_j",
    "potential_energy_j",
    "spring_energy_j",
    "motor_work_j",
    "damper_loss_j",
    "friction_loss_j",
    "abs_motor_work_j",
];

pub(super) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

/// A temporary sibling of `path` that no other writer uses (process id and
/// a per-process counter in the name).
pub fn private_sibling(path: &Path, tag: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path.file_name().map_or("out".into(), |f| f.to_string_lossy().to_string());
    path.with_file_name(format!(".{name}.{}.{n}.{tag}", std::process::id()))
}

/// Whether a file can be made in the directory `dir`: one is made under a
/// private name ([`private_sibling`] of `dir/probe`) and removed again, so
/// no other process's file is touched. Checked before the work, where the
/// results will go.
pub fn probe_writable(dir: &Path) -> std::io::Result<()> {
    let probe = private_sibling(&dir.join("probe"), "probe");
    fs::File::create(&probe)?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

/// Whether `name` is a file [`probe_writable`] makes (one left by a
/// process killed in the microseconds it exists is no one's data).
pub fn is_probe(name: &str) -> bool {
    name.starts_with(".probe.") && name.ends_with(".probe")
}

/// Write `bytes` to `path` through a private temporary sibling and a rename
/// (making the parent directories first).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        fs::create_dir_all(dir).map_err(io(dir))?;
    }
    write_atomic_in(path, bytes)
}

/// Each of `files` into `dir` (made if missing, with the subdirectories
/// the names hold): every file written under a temporary name and all of
/// them synced together first, then all renamed into place, so that a
/// failure while writing replaces none of them and a killed process can
/// mix old and new files only in the few microseconds of the renames. A
/// name that is a stream, a device or a pipe (written into, never replaced)
/// is written after the others are staged and synced, just before the
/// renames.
pub fn write_files(dir: &Path, files: &crate::report::files::Files) -> Result<(), OutputError> {
    check_places(dir, files.names())?;
    fs::create_dir_all(dir).map_err(io(dir))?;
    // Declared first, dropped last: on a failure the subdirectories this
    // call made go again once the temporary files in them have gone (on
    // success they hold files and stay).
    let mut made = vec![];
    let (mut staged, mut into) = (vec![], vec![]);
    for (name, bytes) in files.iter() {
        let path = dir.join(name);
        if let Some(sub) = path.parent() {
            made.push(super::run_dir::MadeDirs::before_making(sub));
            fs::create_dir_all(sub).map_err(io(sub))?;
        }
        if written_into(&path) {
            into.push((path, bytes));
        } else {
            // Dropped on an early return: the temporary files go.
            staged.extend(stage(&path, bytes)?);
        }
    }
    // Synced before anything goes to a stream: a failing sync sends nothing.
    sync_staged(&mut staged)?;
    for (path, bytes) in into {
        stage(&path, bytes)?;
    }
    staged.into_iter().try_for_each(Staged::put_in_place)
}

/// Whether each of `names` (paths relative to `dir`, as [`write_files`]
/// takes them; one ending in `/` a directory) can go there: `dir` and every
/// directory on the way absent or a directory, the file itself absent or
/// not a directory. Cheap (a `stat` a path), so a command calls it before
/// its work, and `write_files` again: what is in the way is the user's to
/// move (exit 2), not a failure. Links are followed: these commands add
/// files to a directory, through a link as a shell's redirection would,
/// where a run's commit replaces whole entries and so refuses any link
/// (`run_dir::check_replaceable`).
pub fn check_places<'a>(
    dir: &Path,
    names: impl IntoIterator<Item = &'a str>,
) -> Result<(), OutputError> {
    let in_the_way = |path: PathBuf, wanted, found| OutputError::InTheWay { path, wanted, found };
    if fs::metadata(dir).is_ok_and(|m| !m.is_dir()) {
        return Err(in_the_way(dir.to_path_buf(), "a directory of files", "it is not a directory"));
    }
    let mut seen = std::collections::HashSet::new();
    for name in names {
        let mut at = dir.to_path_buf();
        let parts: Vec<&str> = name.split('/').filter(|p| !p.is_empty()).collect();
        for (i, part) in parts.iter().enumerate() {
            at.push(part);
            // (A name ending in `/` is a directory: every part is one.)
            let last = i + 1 == parts.len() && !name.ends_with('/');
            if !last && !seen.insert(at.clone()) {
                continue;
            }
            // `metadata` follows links: a link to a directory is a directory
            // to write into, a link to a file a file written through.
            let Ok(meta) = fs::metadata(&at) else {
                // (A dangling link where the file goes is replaced by it.)
                if !last && fs::symlink_metadata(&at).is_ok() {
                    let found = "it is a symbolic link to nothing";
                    return Err(in_the_way(at, "a directory of files", found));
                }
                break;
            };
            if !last && !meta.is_dir() {
                return Err(in_the_way(at, "a directory of files", "it is not a directory"));
            }
            if last && meta.is_dir() {
                return Err(in_the_way(at, "a file", "it is a directory"));
            }
        }
    }
    Ok(())
}

/// The staged files synced together ([`super::sync::all`]: one journal
/// commit for the set) and closed.
fn sync_staged(staged: &mut [Staged]) -> Result<(), OutputError> {
    let files: Vec<_> = staged
        .iter_mut()
        .filter_map(|s| s.file.take().map(|f| super::sync::Unsynced::new(&s.path, f)))
        .collect();
    super::sync::all(&files)
}

/// Whether `path` is written into rather than replaced: one of this
/// process's own streams, a device or a pipe (see [`stage`]).
fn written_into(path: &Path) -> bool {
    own_stream(path).is_some() || is_device(path)
}

/// A device or a pipe: neither a file nor a directory.
fn is_device(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// `bytes` as the new file `path` inside a run's private directory, which
/// nothing else writes into: created (never replacing), written, synced. No
/// temporary name: the directory's commit is the step that puts it in place.
pub fn write_private(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = fs::OpenOptions::new().write(true).create_new(true).open(path).map_err(io(path))?;
    f.write_all(bytes).and_then(|()| super::sync::data(&f)).map_err(io(path))
}

/// [`write_atomic`] into a directory that must exist already (a run's
/// private directory: if an interrupt removed it, this fails rather than
/// making it again).
pub fn write_atomic_in(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    match stage(path, bytes)? {
        Some(mut staged) => {
            sync_staged(std::slice::from_mut(&mut staged))?;
            staged.put_in_place()
        }
        None => Ok(()),
    }
}

/// A file written under a private temporary name beside the file it will
/// replace, to be synced ([`sync_staged`]) and renamed into place
/// ([`Staged::put_in_place`]); removed if dropped before.
struct Staged {
    /// As given (errors name it).
    path: PathBuf,
    /// What the rename replaces (a symbolic link's target).
    real: PathBuf,
    tmp: Option<PathBuf>,
    /// The written file until it is synced.
    file: Option<fs::File>,
}

impl Staged {
    fn put_in_place(mut self) -> Result<(), OutputError> {
        let Some(tmp) = self.tmp.take() else { return Ok(()) };
        fs::rename(&tmp, &self.real).map_err(|e| {
            let _ = fs::remove_file(&tmp);
            io(&self.path)(e)
        })
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(tmp) = self.tmp.take() {
            let _ = fs::remove_file(tmp);
        }
    }
}

/// `bytes` for `path`: under a temporary name to be renamed into place, or
/// (`None`) written already where no rename may go.
fn stage(path: &Path, bytes: &[u8]) -> Result<Option<Staged>, OutputError> {
    // One of this process's own streams (`--out /dev/stdout`, through
    // /proc/self/fd/1 to the file a shell redirected it to): written as the
    // stream, which keeps the shell's `>>`; resolved and renamed over, that
    // file lost what it held.
    if let Some(fd) = own_stream(path) {
        return write_stream(path, fd, bytes).map(|()| None);
    }
    // A device or a pipe (`--out /dev/null`, a FIFO) is written into: the
    // rename would put a regular file where its node was (run as root, in
    // place of /dev/null itself).
    if is_device(path) {
        return write_into(path, bytes).map(|()| None);
    }
    // A directory where the file goes fails here, before any file of a set
    // is renamed into place, as its rename would (`check_places` found any
    // that was there before: this is one made since).
    if fs::metadata(path).is_ok_and(|m| m.is_dir()) {
        let path = path.to_path_buf();
        return Err(OutputError::InTheWay { path, wanted: "a file", found: "it is a directory" });
    }
    // A symbolic link to a file: the file it points to is replaced, as a
    // redirection writes it, not the link (the errors name what was given).
    let target = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(path).ok(),
        _ => None,
    };
    let real = target.unwrap_or_else(|| path.to_path_buf());
    let tmp: PathBuf = private_sibling(&real, "partial");
    let mut staged = Staged { path: path.to_path_buf(), real, tmp: Some(tmp.clone()), file: None };
    let mut f = fs::File::create(&tmp).map_err(io(path))?;
    f.write_all(bytes).map_err(io(path))?;
    // Kept open only for a sync to come (`--no-fsync`: closed here).
    staged.file = super::sync::on().then_some(f);
    Ok(Some(staged))
}

/// The descriptor `path` names if it is one of this process's open files:
/// `/dev/stdout`, `/dev/stderr`, `/dev/fd/N`, `/proc/self/fd/N`, or a link
/// that leads to one of those.
fn own_stream(path: &Path) -> Option<i32> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let fd = match p.to_str()? {
            "/dev/stdout" => Some("1"),
            "/dev/stderr" => Some("2"),
            s => s.strip_prefix("/dev/fd/").or_else(|| s.strip_prefix("/proc/self/fd/")),
        };
        if let Some(n) = fd {
            return n.parse().ok();
        }
        let next = fs::read_link(&p).ok()?;
        p = if next.is_absolute() { next } else { p.parent()?.join(next) };
    }
    None
}

/// `bytes` to this process's descriptor `fd` (see [`own_stream`]).
fn write_stream(path: &Path, fd: i32, bytes: &[u8]) -> Result<(), OutputError> {
    let written = match fd {
        1 => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes).and_then(|()| out.flush())
        }
        2 => std::io::stderr().lock().write_all(bytes),
        // Another descriptor: opened again at its end.
        _ => fs::OpenOptions::new().append(true).open(path).and_then(|mut f| f.write_all(bytes)),
    };
    written.map_err(io(path))
}

/// `bytes` into a device or a pipe. A pipe is opened without waiting: one
/// no process reads is an error at once, not a wait for ever (a command
/// holding off signals meanwhile could not be interrupted).
fn write_into(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
        if fs::metadata(path).map_err(io(path))?.file_type().is_fifo() {
            let f = fs::OpenOptions::new()
                .write(true)
                .custom_flags(libc::O_NONBLOCK)
                .open(path)
                .map_err(|e| match e.raw_os_error() {
                    // Bad input (exit 2), like a path that cannot be written.
                    Some(libc::ENXIO) => OutputError::NoReader { path: path.to_path_buf() },
                    _ => io(path)(e),
                })?;
            set_blocking(&f).map_err(io(path))?;
            return (&f).write_all(bytes).map_err(io(path));
        }
    }
    let written =
        fs::OpenOptions::new().write(true).open(path).and_then(|mut f| f.write_all(bytes));
    written.map_err(io(path))
}

/// The pipe's writes wait for its reader again (opened without waiting).
#[cfg(unix)]
fn set_blocking(f: &fs::File) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    // SAFETY: fcntl on a descriptor `f` keeps open for the calls.
    let flags = unsafe { libc::fcntl(f.as_raw_fd(), libc::F_GETFL) };
    if flags < 0
        || unsafe { libc::fcntl(f.as_raw_fd(), libc::F_SETFL, flags & !libc::O_NONBLOCK) } < 0
    {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

/// Rows of strings as CSV bytes (the first row is the header).
pub fn csv_bytes<R: AsRef<[String]>>(rows: &[R]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.write_record(r.as_ref())?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// One row of trace.csv (each f64 in its shortest round-trip form, as
/// `zmij` writes it: about ten times faster than `Display` and twice as fast
/// as `ryu`, and it parses back to the same bits), the mode as `slip+`,
/// `slip-` or `stick`, appended to `row` with its newline. Bytes, not a
/// `String`: the row is ASCII, and pushing bytes is 15 % faster.
pub fn sample_row(s: &Sample, row: &mut Vec<u8>) {
    // The numeric columns in order; `mode` goes after the seventh (X).
    let all = crate::export::numeric_row(s);
    let (nums, rest) = all.split_at(7);
    let mut buf = zmij::Buffer::new();
    // 19 fields of at most 25 bytes: one reservation a row.
    row.reserve(19 * 26);
    for &v in nums {
        push_f64(row, &mut buf, v);
        row.push(b',');
    }
    row.extend_from_slice(s.mode.as_str().as_bytes());
    for &v in rest {
        row.push(b',');
        push_f64(row, &mut buf, v);
    }
    row.push(b'\n');
}

/// `v` as every CSV capsim writes has it: trace.csv's form (`push_f64`),
/// shortest round-trip, with an exponent for the very large and very small
/// (`1e-300`, where `Display` writes 301 digits).
pub fn number(v: f64) -> String {
    let mut t = vec![];
    push_f64(&mut t, &mut zmij::Buffer::new(), v);
    // ASCII digits, signs, `.`, `e`, `NaN`, `inf`.
    String::from_utf8(t).unwrap_or_default()
}

/// `v` as trace.csv writes it: whole numbers without `.0` (`1`, not `1.0`),
/// positive exponents without `+` (`1e22`): the text the files have always
/// had, so old files compare byte for byte.
fn push_f64(row: &mut Vec<u8>, buf: &mut zmij::Buffer, v: f64) {
    if !v.is_finite() {
        row.extend_from_slice(v.to_string().as_bytes());
        return;
    }
    let t = buf.format_finite(v).as_bytes();
    let t = t.strip_suffix(b".0").unwrap_or(t);
    // `+` appears only in `e+NN`, which zmij writes from 1e16 on: most
    // numbers skip the search (this runs for every number of the trace).
    let plus = if v.abs() >= 1e15 { t.iter().position(|&c| c == b'+') } else { None };
    match plus {
        Some(plus) => {
            row.extend_from_slice(&t[..plus]);
            row.extend_from_slice(&t[plus + 1..]);
        }
        None => row.extend_from_slice(t),
    }
}

/// The header line of trace.csv.
pub fn header_row() -> String {
    let mut h = COLUMNS.join(",");
    h.push('\n');
    h
}

/// trace.csv of an in-memory trace (cannot fail: the `Result` keeps the
/// signature of a writer).
pub fn trace_csv(trace: &Trace) -> Result<Vec<u8>, OutputError> {
    let mut out = header_row().into_bytes();
    for s in &trace.samples {
        sample_row(s, &mut out);
    }
    Ok(out)
}

/// Write `DIR/trace.csv` and `DIR/summary.json`.
pub fn write_run(dir: &Path, trace: &Trace, summary: &Summary) -> Result<(), OutputError> {
    let csv_path = dir.join("trace.csv");
    let bytes = trace_csv(trace)?;
    let json_path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary)
        .map_err(|source| OutputError::Json { path: json_path.clone(), source })?;
    write_atomic(&csv_path, &bytes)?;
    write_atomic(&json_path, &json)
}

#[cfg(test)]
mod tests {
    use super::{check_places, push_f64};
    use crate::error::OutputError;
    use std::fs;

    /// An empty scratch directory of this test process, named for the test.
    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("capsim-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A set of files fails as a whole while they are written: the file
    /// before the one that cannot be written is not replaced, and no
    /// temporary file is left; written whole, every file is replaced.
    #[test]
    fn a_set_of_files_is_replaced_only_once_all_are_written() {
        let dir = scratch("files");
        std::fs::create_dir_all(dir.join("sub.svg")).unwrap();
        std::fs::write(dir.join("a.csv"), "old").unwrap();
        std::fs::write(dir.join("f"), "a file, not a directory").unwrap();
        let listing = || {
            let mut v: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        };
        let before = listing();
        for second in ["f/b.csv", "sub.svg"] {
            let mut files = crate::report::files::Files::new();
            files.add("a.csv", "new");
            // A subdirectory made for the set goes again with it.
            files.add("made/c.csv", "c");
            files.add(second, "x");
            assert!(super::write_files(&dir, &files).is_err(), "{second}");
            assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "old", "{second}");
            assert_eq!(listing(), before, "{second}: temporary files left");
        }
        let mut files = crate::report::files::Files::new();
        files.add("a.csv", "new");
        files.add("d/b.csv", "b");
        super::write_files(&dir, &files).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "new");
        assert_eq!(std::fs::read_to_string(dir.join("d/b.csv")).unwrap(), "b");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    fn text(v: f64) -> String {
        let mut row = vec![];
        push_f64(&mut row, &mut zmij::Buffer::new(), v);
        String::from_utf8(row).unwrap()
    }

    /// `is_probe` knows the names `probe_writable` makes (a sweep keeps
    /// them out of what it calls a user's files), and no output's.
    #[test]
    fn probe_names_are_known() {
        let made = super::private_sibling(&std::path::Path::new("d").join("probe"), "probe");
        assert!(super::is_probe(&made.file_name().unwrap().to_string_lossy()));
        assert!(!super::is_probe("sweep.csv") && !super::is_probe(".capsim.lock"));
    }

    /// A directory where a file goes, and a file where a directory goes
    /// (`sub/` names one), are refused and named; what is of the right kind
    /// (a directory again, a file to replace, a link to either) passes.
    #[test]
    fn places_of_the_wrong_kind_are_named() {
        let dir = scratch("places");
        fs::create_dir(dir.join("sub")).unwrap();
        fs::write(dir.join("sub/f.svg"), "old").unwrap();
        fs::write(dir.join("file"), "x").unwrap();
        std::os::unix::fs::symlink("sub", dir.join("link")).unwrap();
        fs::create_dir(dir.join("g")).unwrap();
        assert!(check_places(&dir, ["sub/", "sub/f.svg", "link/f.svg", "new/a/b.csv"]).is_ok());
        for (names, bad, found) in [
            (["g"], "g", "it is a directory"),
            (["file/"], "file", "it is not a directory"),
            (["file/x.csv"], "file", "it is not a directory"),
        ] {
            match check_places(&dir, names) {
                Err(OutputError::InTheWay { path, found: f, .. }) => {
                    assert_eq!((path, f), (dir.join(bad), found));
                }
                other => panic!("{names:?}: {other:?}"),
            }
        }
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn numbers_keep_the_text_trace_csv_always_had() {
        // What ryu and `Display` wrote before zmij: whole numbers without
        // `.0`, exponents without `+`.
        let cases = [
            (1.0, "1"),
            (-0.0, "-0"),
            (0.0, "0"),
            (100.0, "100"),
            (0.1, "0.1"),
            (1e-5, "0.00001"),
            (1e-7, "1e-7"),
            (-2.5e-12, "-2.5e-12"),
            (1e15, "1000000000000000"),
            (1e16, "1e16"),
            (-1.2345678901234568e17, "-1.2345678901234568e17"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (v, want) in cases {
            assert_eq!(text(v), want, "{v:e}");
            assert_eq!(super::number(v), want, "{v:e}");
        }
        assert_eq!(super::number(1e-300), "1e-300");
    }

    proptest::proptest! {
        #[test]
        fn every_finite_f64_parses_back_to_its_bits(bits in proptest::num::u64::ANY) {
            let v = f64::from_bits(bits);
            proptest::prop_assume!(v.is_finite());
            let t = text(v);
            proptest::prop_assert!(!t.contains('+'), "{}", t);
            proptest::prop_assert_eq!(t.parse::<f64>().unwrap().to_bits(), bits);
        }
    }

    /// A named pipe (as a device, `--out /dev/null` say) is written into,
    /// not replaced by a regular file: run as root, the rename put a file
    /// where /dev/null was.
    #[cfg(unix)]
    #[test]
    fn a_pipe_or_device_is_written_into_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = scratch("fifo");
        let fifo = dir.join("pipe");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a system call on a NUL-terminated path that outlives it.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        // Until the reader has the pipe open, the write is refused (no
        // process reads it), not left waiting.
        let t0 = std::time::Instant::now();
        while let Err(e) = super::write_atomic(&fifo, b"value\n1\n") {
            assert!(
                matches!(e, crate::error::OutputError::NoReader { .. }) && e.is_bad_input(),
                "{e}"
            );
            assert!(t0.elapsed() < std::time::Duration::from_secs(20), "never read");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        // Before the reader is joined: replaced, the pipe would never get
        // its writer and the reader would wait for ever.
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        assert_eq!(reader.join().unwrap(), b"value\n1\n");
        let names: Vec<_> =
            std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["pipe"], "no temporary sibling left");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A symbolic link to a file stays a link: the file it points to gets
    /// the new bytes (the link was replaced by a file, the target left old).
    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_written_through() {
        let dir = scratch("link");
        std::fs::create_dir_all(dir.join("real")).unwrap();
        std::fs::write(dir.join("real/report.md"), "old").unwrap();
        std::os::unix::fs::symlink("real/report.md", dir.join("link.md")).unwrap();
        super::write_atomic(&dir.join("link.md"), b"new").unwrap();
        let link = std::fs::symlink_metadata(dir.join("link.md")).unwrap();
        assert!(link.file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(dir.join("real/report.md")).unwrap(), "new");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
