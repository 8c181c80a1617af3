//! Helpers of the fault-and-abuse tests: the real `chuteflow` binary as a child process
//! (its log captured), a small tmpfs to fill, and scenarios of chosen cost.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// The `chuteflow` binary serving on a free port, with its stderr log captured.
pub struct Server {
    pub child: Child,
    pub base: String,
    pub log: Arc<Mutex<Vec<String>>>,
}

/// A failing test must not leave the server running.
impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The binary's command with test defaults (free port, one worker and solver thread);
/// `env` adds or overrides settings.
pub fn command(db: &Path, env: &[(&str, &str)]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_chuteflow"));
    c.arg("serve")
        .env("CHUTEFLOW_BIND", "127.0.0.1:0")
        .env("CHUTEFLOW_DATABASE", db)
        .env("CHUTEFLOW_WORKERS", "1")
        .env("CHUTEFLOW_SOLVER_THREADS", "1")
        .env("CHUTEFLOW_MAX_CELLS", "20000")
        .env("RUST_LOG", "info")
        .env_remove("CHUTEFLOW_TOKEN")
        .env_remove("CHUTEFLOW_TOKENS_FILE")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    for (k, v) in env {
        c.env(k, v);
    }
    c
}

/// Starts the binary and waits until it reports its address.
pub fn start(db: &Path, env: &[(&str, &str)]) -> Server {
    let mut server = spawn_logged(command(db, env), "listening on http://");
    let address = server
        .log_lines("listening on http://")
        .first()
        .and_then(|l| l.split("listening on http://").nth(1))
        .and_then(|rest| rest.split_whitespace().next())
        .map(str::to_string)
        .expect("the address line");
    server.base = format!("http://{address}");
    server
}

/// Starts `chuteflow worker` on `database` (one job at a time, one solver thread; `env`
/// adds or overrides settings) and waits until it says it started.
pub fn start_worker(database: &str, env: &[(&str, &str)]) -> Server {
    let mut c = command(Path::new(database), env);
    c.env_remove("CHUTEFLOW_BIND")
        .env_remove("CHUTEFLOW_WORKERS");
    // `command` names the `serve` subcommand first: replace the arguments.
    let mut worker = Command::new(c.get_program());
    worker.arg("worker");
    for (k, v) in c.get_envs() {
        match v {
            Some(v) => worker.env(k, v),
            None => worker.env_remove(k),
        };
    }
    worker
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    spawn_logged(worker, "worker started")
}

/// Spawns `cmd`, collects its log and waits (30 s at most) for a line with `ready`.
fn spawn_logged(mut cmd: Command, ready: &str) -> Server {
    let mut child = cmd.spawn().expect("binary starts");
    let stderr = child.stderr.take().unwrap();
    let log = Arc::new(Mutex::new(Vec::new()));
    let (tx, rx) = mpsc::channel();
    let lines = log.clone();
    let ready = ready.to_string();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            let is_ready = line.contains(&ready);
            lines.lock().unwrap().push(line);
            if is_ready {
                let _ = tx.send(());
            }
        }
    });
    rx.recv_timeout(Duration::from_secs(30))
        .unwrap_or_else(|_| panic!("the process is ready; log: {:?}", log.lock().unwrap()));
    Server {
        child,
        base: String::new(),
        log,
    }
}

impl Server {
    /// Log lines so far that contain `needle`.
    pub fn log_lines(&self, needle: &str) -> Vec<String> {
        self.log
            .lock()
            .unwrap()
            .iter()
            .filter(|l| l.contains(needle))
            .cloned()
            .collect()
    }

    /// The whole log so far.
    pub fn log_text(&self) -> String {
        self.log.lock().unwrap().join("\n")
    }

    /// Sends SIGTERM; returns the exit status and how long the process took to end.
    pub fn terminate(&mut self, limit: Duration) -> (Option<ExitStatus>, Duration) {
        signal(self.child.id(), "TERM");
        let t = Instant::now();
        while t.elapsed() < limit {
            if let Some(status) = self.child.try_wait().unwrap() {
                return (Some(status), t.elapsed());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        (None, t.elapsed())
    }

    /// The process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Whether the process has ended (reaping it), and how.
    pub fn exited(&mut self) -> Option<ExitStatus> {
        self.child.try_wait().unwrap()
    }

    /// The server's resident set size (kB, `VmRSS` of /proc/PID/status).
    pub fn rss_kb(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.split_whitespace().next()?.parse().ok())
            .unwrap()
    }
}

pub fn signal(pid: u32, name: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{name}"), &pid.to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

/// Runs the binary with `env`, which must not start: its exit status and stderr. A server
/// that does start is killed after 20 s (status `None`).
pub fn run_to_exit(db: &Path, env: &[(&str, &str)]) -> (Option<ExitStatus>, String) {
    use std::io::Read;
    let mut child = command(db, env).spawn().expect("binary runs");
    let mut stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = stderr.read_to_string(&mut text);
        text
    });
    let t = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if t.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    (status, reader.join().unwrap())
}

/// A small tmpfs mounted on a temporary directory (unmounted on drop), to make the disk
/// full for real. Mounting needs root: the tests that use it are `#[ignore = "needs root"]`
/// and run by `.ci/run` (as root); they fail, not skip, where the mount is refused.
pub struct Tmpfs {
    pub dir: tempfile::TempDir,
}

impl Tmpfs {
    pub fn mount(megabytes: u32) -> Tmpfs {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={megabytes}m"), "tmpfs"])
            .arg(dir.path())
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "cannot mount a tmpfs here: this test needs root");
        Tmpfs { dir }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Fills the file system: writes a filler file until the disk is full.
    pub fn fill(&self) {
        use std::io::Write;
        let mut f = std::fs::File::create(self.path("filler")).unwrap();
        let block = vec![0xA5u8; 64 * 1024];
        loop {
            if f.write_all(&block).is_err() {
                break;
            }
        }
        // The last partial block: byte by byte until not even one fits.
        while f.write_all(&[0]).is_ok() {}
        let _ = f.sync_all();
    }

    /// Frees the space the filler took.
    pub fn free(&self) {
        let _ = std::fs::remove_file(self.path("filler"));
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount")
            .args(["-l"])
            .arg(self.dir.path())
            .status();
    }
}

/// A tiny scenario (48 × 16 cells) simulated for `end_time_s`.
pub fn tiny(end_time_s: f64) -> Value {
    json!({
        "name": "tiny",
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 48, "cells_y": 16 },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": end_time_s, "drain_start_s": null, "snapshot_interval_s": end_time_s / 4.0 },
        "numerics": { "max_time_step_s": null }
    })
}

/// A scenario whose JSON is large (a circle as a polygon of `n` vertices): its insert needs
/// new pages.
pub fn bulky(n: usize) -> Value {
    let mut s = tiny(0.2);
    let vertices: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            [0.3 + 0.05 * a.cos(), 0.05 * a.sin()]
        })
        .collect();
    s["obstacles"] = json!([{ "type": "polygon", "vertices_m": vertices }]);
    s
}

/// A run of about 5 s on one thread (96 × 32 cells, 4 s simulated, capped steps), with a
/// snapshot every simulated second.
pub fn medium() -> Value {
    json!({
        "name": "medium",
        "domain": { "length_m": 0.6, "width_m": 0.2, "cells_x": 96, "cells_y": 32 },
        "obstacles": [{ "type": "rectangle", "front_x_m": 0.2, "center_y_m": 0.0, "length_m": 0.03, "width_m": 0.08 }],
        "schedule": { "end_time_s": 4.0, "drain_start_s": null, "snapshot_interval_s": 1.0 },
        "numerics": { "max_time_step_s": 0.0001 }
    })
}

/// Polls job `id` until `done` holds; panics on a `failed` job and after `timeout`. Returns
/// the last status and every status seen.
pub async fn watch(
    api: &crate::common::Api,
    id: &str,
    timeout: Duration,
    done: impl Fn(&Value) -> bool,
) -> (Value, Vec<String>) {
    let start = Instant::now();
    let mut seen: Vec<String> = Vec::new();
    loop {
        let r = api.get(&format!("/jobs/{id}")).await;
        if r.status() == 200 {
            let body: Value = r.json().await.unwrap();
            let status = body["status"].as_str().unwrap_or_default().to_string();
            assert_ne!(status, "failed", "the job failed: {body}");
            if seen.last() != Some(&status) {
                seen.push(status);
            }
            if done(&body) {
                return (body, seen);
            }
        }
        assert!(
            start.elapsed() < timeout,
            "timed out on job {id}; statuses {seen:?}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

/// A polygon approximating a circle of radius `r` about (`cx`, `cy`) with `n` vertices.
pub fn ring(cx: f64, cy: f64, r: f64, n: usize) -> Value {
    let vertices: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            [cx + r * a.cos(), cy + r * a.sin()]
        })
        .collect();
    json!({ "type": "polygon", "vertices_m": vertices })
}
