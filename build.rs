//! Embeds the git commit the crate is built from, when it is built from a git checkout, as
//! `DG_GIT_COMMIT` (a result file's `provenance.commit`); with "-dirty" appended when the
//! checkout has uncommitted changes to tracked files. Outside git (a crate from a tarball) the
//! variable is not set and results say `null`.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let Some(commit) = git(&["rev-parse", "HEAD"]) else {
        return;
    };
    // Rebuild when HEAD moves or the branch it names does.
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        println!("cargo:rerun-if-changed={dir}/HEAD");
        if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
            if let Some(common) = git(&["rev-parse", "--git-common-dir"]) {
                println!("cargo:rerun-if-changed={common}/{r}");
            }
        }
        println!("cargo:rerun-if-changed={dir}/index");
    }
    // And when the sources change, so that "-dirty" follows an edit: the CLI and the Python
    // wheel built from one checkout then say the same (the python tests compare them).
    for sources in [
        "src",
        "python/src",
        "python/diffusion_guidance",
        "Cargo.toml",
    ] {
        println!("cargo:rerun-if-changed={sources}");
    }
    let dirty =
        git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    let suffix = if dirty { "-dirty" } else { "" };
    println!("cargo:rustc-env=DG_GIT_COMMIT={commit}{suffix}");
}
