//! Downloads do not exhaust memory (issue 15.6), on the real binary: field downloads stream
//! from storage a piece at a time, so 20 clients that ask for a 1 M-cell field (4 MB) and
//! then stop reading keep the server's RSS growth far below 20 × 4 MB; such clients, and a
//! request sent in part, are dropped after the idle timeout.
//!
//! The full-size figures (50 downloads of a 4 M-cell field and 200 stalled clients) come from
//! `scripts/download_memory.py`; see docs/performance.md, "Service performance".

use crate::common;
use crate::faults_common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use common::Api;
use faults_common::{Server, start, watch};
use serde_json::json;

/// The small scenario on a 2000 × 500 grid (1 M cells), a few steps.
fn million_cells() -> serde_json::Value {
    let mut s = common::small_scenario();
    s["domain"]["cells_x"] = json!(2000);
    s["domain"]["cells_y"] = json!(500);
    s["schedule"]["end_time_s"] = json!(0.002);
    s["schedule"]["snapshot_interval_s"] = json!(0.002);
    s
}

/// Sends a GET of `path` asking for NPY and reads nothing: a stalled client.
fn stalled(base: &str, path: &str) -> TcpStream {
    let address = base.trim_start_matches("http://");
    let mut s = TcpStream::connect(address).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {address}\r\nAccept: application/x-npy\r\n\r\n"
    )
    .unwrap();
    s
}

/// The largest RSS (kB) seen over `span`.
fn peak_rss(server: &Server, span: Duration) -> u64 {
    let t = Instant::now();
    let mut peak = 0;
    while t.elapsed() < span {
        peak = peak.max(server.rss_kb());
        std::thread::sleep(Duration::from_millis(20));
    }
    peak
}

/// Reads what a stalled client was sent, until the server closes (or 5 s pass).
fn drain(mut s: TcpStream) -> (usize, bool) {
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let (mut total, mut buf) = (0, vec![0u8; 1 << 16]);
    loop {
        match s.read(&mut buf) {
            Ok(0) => return (total, true),
            Ok(n) => total += n,
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => return (total, false),
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => return (total, false),
            Err(_) => return (total, true),
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn stalled_downloads_hold_little_memory_and_time_out() {
    let (_dir, db) = common::temp_db();
    let env = [
        ("CHUTEFLOW_MAX_CELLS", "1000000"),
        ("CHUTEFLOW_IDLE_TIMEOUT_S", "2"),
    ];
    let server = start(&db, &env);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&million_cells()).await;
    watch(&api, &id, Duration::from_secs(120), |s| {
        s["status"] == "successful"
    })
    .await;
    let path = format!("/jobs/{id}/results/deposit?field=u");
    // One whole download: the body is the NPY of the field.
    let r = api.get(&path).await;
    assert_eq!(r.status(), 200);
    let npy = r.bytes().await.unwrap();
    let (values, rows, cols) = common::read_npy(&npy);
    assert_eq!((rows, cols, values.len()), (500, 2000, 1_000_000));

    let base = server.rss_kb();
    let clients: Vec<TcpStream> = (0..20).map(|_| stalled(&server.base, &path)).collect();
    let peak = peak_rss(&server, Duration::from_millis(1500));
    let growth_mb = (peak.saturating_sub(base)) as f64 / 1024.0;
    eprintln!(
        "RSS {} MB before, peak {} MB with 20 stalled downloads of 4 MB",
        base / 1024,
        peak / 1024
    );
    // Whole bodies in memory would be 20 × 4 MB (and more while encoding).
    assert!(growth_mb < 30.0, "RSS grew by {growth_mb:.1} MB");

    // A request sent in part is dropped after the idle timeout, and so are the stalled ones.
    let address = server.base.trim_start_matches("http://");
    let mut partial = TcpStream::connect(address).unwrap();
    write!(partial, "GET /health HTTP/1.1\r\nHost: x\r\n").unwrap();
    std::thread::sleep(Duration::from_secs(3));
    let (got, closed) = drain(partial);
    assert!(
        closed && got == 0,
        "partial request: {got} bytes, closed {closed}"
    );
    // (A body may fit in the socket buffers whole: then the idle keep-alive is dropped.)
    for client in clients {
        let (got, closed) = drain(client);
        assert!(
            closed,
            "a stalled download is still connected after {got} bytes"
        );
    }
    assert_eq!(api.get("/health").await.status(), 200);
    drop(server);
}
