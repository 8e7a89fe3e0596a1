//! Writing results so that nothing is half-written: everything goes to a temporary sibling
//! first and is renamed into place only when complete.

use std::path::{Path, PathBuf};

use crate::report::Outcome;

fn tmp_sibling(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    parent.join(format!(".{name}.{tag}-{}", std::process::id()))
}

/// Writes `text` to `path` through a temporary file in the same directory and a rename.
pub fn write_file_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = tmp_sibling(path, "tmp");
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: {e}", path.display())
    })
}

/// Writes `results.csv`, `report.md` and the plots into `dir`. They are produced in a
/// temporary directory beside `dir`; if `dir` does not exist the whole directory is renamed
/// into place, otherwise each finished file is renamed into it. On any error the temporary
/// directory is removed and `dir` is left as it was.
pub fn write_out_dir(o: &Outcome, dir: &Path, csv: &str, report_md: &str) -> Result<(), String> {
    let tmp = tmp_sibling(dir, "partial");
    let build = || -> Result<(), String> {
        std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        let w = |name: &str, text: &str| {
            let p = tmp.join(name);
            std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
        };
        w("results.csv", csv)?;
        w("report.md", report_md)?;
        crate::plot::write_all(o, &tmp)?;
        Ok(())
    };
    if let Err(e) = build() {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    let commit = || -> Result<(), String> {
        if !dir.exists() {
            return std::fs::rename(&tmp, dir).map_err(|e| format!("{}: {e}", dir.display()));
        }
        let entries = std::fs::read_dir(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        for entry in entries {
            let entry = entry.map_err(|e| e.to_string())?;
            let to = dir.join(entry.file_name());
            std::fs::rename(entry.path(), &to).map_err(|e| format!("{}: {e}", to.display()))?;
        }
        std::fs::remove_dir(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))
    };
    let r = commit();
    if r.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    r
}
