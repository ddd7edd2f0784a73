//! `Model::from_file` on a path that is not a regular file returns an error at once.
//!
//! What broke (issue 24, C2): on a FIFO with no writer it blocked forever (opening a FIFO for
//! reading waits for a writer), and from Python it held the GIL, deaf to Ctrl-C. A folder and
//! a device (`/dev/zero`, which never ends) are refused the same way, before being opened;
//! a symbolic link to a regular model file is still read.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use parastiff::{Error, Model};

/// `from_file(path)` on another thread, so that a regression fails this test instead of
/// hanging the suite: its result within 10 s, or `None`.
fn from_file_within_10_s(path: &Path) -> Option<Result<Model, Error>> {
    let (send, receive) = mpsc::channel();
    let path = path.to_path_buf();
    std::thread::spawn(move || {
        let _ = send.send(Model::from_file(path));
    });
    receive.recv_timeout(Duration::from_secs(10)).ok()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("parastiff-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The refusal: an `InvalidModel` naming the path, saying what the file is.
fn assert_refused(path: &Path, kind: &str) {
    let result = from_file_within_10_s(path).expect("from_file returned within 10 s");
    match result {
        Err(Error::InvalidModel {
            source_name,
            reason,
            ..
        }) => {
            assert_eq!(source_name, path.display().to_string());
            assert!(reason.contains("not a regular file"), "{reason}");
            assert!(reason.contains(kind), "{reason}");
        }
        other => panic!("{}: expected InvalidModel, got {other:?}", path.display()),
    }
}

#[cfg(unix)]
#[test]
fn a_fifo_without_a_writer_is_refused_not_waited_for() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("model.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: no mkfifo");
        return;
    }
    assert_refused(&fifo, "a FIFO");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_device_that_never_ends_is_refused() {
    assert_refused(Path::new("/dev/zero"), "a device");
}

#[test]
fn a_folder_is_refused() {
    let dir = temp_dir("folder");
    assert_refused(&dir, "a folder");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_link_to_a_model_file_is_read() {
    let dir = temp_dir("link");
    let file = dir.join("real.toml");
    let text = Model::preset("tripteron").unwrap().to_toml();
    std::fs::write(&file, &text).unwrap();
    let link = dir.join("link.toml");
    std::os::unix::fs::symlink(&file, &link).unwrap();
    let model = from_file_within_10_s(&link)
        .expect("returned")
        .expect("read");
    assert_eq!(model, Model::from_toml_str(&text).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}
