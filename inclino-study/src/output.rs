//! Writing results so that nothing is half-written: everything goes to a temporary sibling
//! (tempfile) first and is renamed into place only when complete.

use std::io::Write as _;
use std::path::Path;

use anyhow::Context;

use crate::model::Outcome;

fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes `text` to `path` through a temporary file in the same directory and a rename.
pub fn write_file_atomic(path: &Path, text: &str) -> anyhow::Result<()> {
    let mut tmp = tempfile::NamedTempFile::new_in(parent_of(path)).with_context(|| {
        format!(
            "{}: cannot create a temporary file beside it",
            path.display()
        )
    })?;
    tmp.write_all(text.as_bytes())
        .with_context(|| format!("{}: cannot write", path.display()))?;
    tmp.persist(path)
        .with_context(|| format!("{}: cannot rename into place", path.display()))?;
    Ok(())
}

/// Writes `results.csv`, `report.md` and the plots into `dir`. They are produced in a
/// temporary directory beside `dir`; if `dir` does not exist the whole directory is renamed
/// into place, otherwise each finished file is renamed into it. On any error the temporary
/// directory is removed and `dir` is left as it was.
pub fn write_out_dir(o: &Outcome, dir: &Path, csv: &str, report_md: &str) -> anyhow::Result<()> {
    let tmp = tempfile::Builder::new()
        .prefix(".inclino-study-partial")
        .tempdir_in(parent_of(dir))
        .with_context(|| {
            format!(
                "{}: cannot create a temporary directory beside it",
                dir.display()
            )
        })?;
    let w = |name: &str, text: &str| {
        let p = tmp.path().join(name);
        std::fs::write(&p, text).with_context(|| format!("{}", p.display()))
    };
    w("results.csv", csv)?;
    w("report.md", report_md)?;
    crate::plot::write_all(o, tmp.path())?;
    if !dir.exists() {
        let kept = tmp.keep();
        return std::fs::rename(&kept, dir).map_err(|e| {
            let _ = std::fs::remove_dir_all(&kept);
            anyhow::anyhow!("{}: {e}", dir.display())
        });
    }
    for entry in std::fs::read_dir(tmp.path())? {
        let entry = entry?;
        let to = dir.join(entry.file_name());
        std::fs::rename(entry.path(), &to).with_context(|| format!("{}", to.display()))?;
    }
    Ok(())
}
