//! Downloads in every format hold bounded memory (issue 31.2), on the real binary: GeoTIFF
//! streams from storage and ESRI ASCII from one shared decode, so 20 stalled clients of each
//! on a 4 MB field keep the RSS growth small; the whole-field encodings (PNG, npz) are
//! bounded by CHUTEFLOW_MAX_ENCODINGS, one more answered 503 problem+json with Retry-After
//! while the streamed formats, and the ESRI ASCII of a field already held, are still served.
//!
//! The full-size figures (2000 × 2000 cells, 50 downloads of each format and 200 stalled
//! clients) come from `scripts/download_memory.py`.

use crate::common;
use crate::faults_common;

use std::time::{Duration, Instant};

use common::Api;
use faults_common::{Server, start, watch};
use serde_json::json;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpSocket, TcpStream};

/// The small scenario on a 2000 × 500 grid (1 M cells), a few steps.
fn million_cells() -> serde_json::Value {
    let mut s = common::small_scenario();
    s["domain"]["cells_x"] = json!(2000);
    s["domain"]["cells_y"] = json!(500);
    s["schedule"]["end_time_s"] = json!(0.002);
    s["schedule"]["snapshot_interval_s"] = json!(0.002);
    s
}

/// A client that asks for `path` and never reads (a 4 KiB receive buffer, so that little
/// of the body leaves the server).
async fn stalled(server: &Server, path: &str) -> TcpStream {
    let address = server.base.trim_start_matches("http://");
    let socket = TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    let mut s = socket.connect(address.parse().unwrap()).await.unwrap();
    s.write_all(format!("GET {path} HTTP/1.1\r\nHost: x\r\n\r\n").as_bytes())
        .await
        .unwrap();
    s
}

/// The largest RSS (kB) seen over `span`.
async fn peak_rss(server: &Server, span: Duration) -> u64 {
    let t = Instant::now();
    let mut peak = 0;
    while t.elapsed() < span {
        peak = peak.max(server.rss_kb());
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    peak
}

async fn status_of(api: &Api, path: &str) -> (u16, reqwest::header::HeaderMap, String) {
    let r = api.get(path).await;
    let (status, headers) = (r.status().as_u16(), r.headers().clone());
    (status, headers, r.text().await.unwrap_or_default())
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_format_is_bounded_and_the_whole_encodings_are_limited() {
    let (_dir, db) = common::temp_db();
    let env = [
        ("CHUTEFLOW_MAX_CELLS", "1000000"),
        ("CHUTEFLOW_MAX_ENCODINGS", "1"),
        ("CHUTEFLOW_IDLE_TIMEOUT_S", "30"),
    ];
    let server = start(&db, &env);
    let api = Api::new(&server.base);
    let id = api.submit_ok(&million_cells()).await;
    watch(&api, &id, Duration::from_secs(120), |s| {
        s["status"] == "successful"
    })
    .await;
    let path = |f: &str| format!("/jobs/{id}/results/deposit?field=u&f={f}");
    let npy = api.get(&path("npy")).await.bytes().await.unwrap();
    let (values, rows, cols) = common::read_npy(&npy);
    assert_eq!((rows, cols), (500, 2000));

    // The streamed GeoTIFF and ESRI ASCII hold the stored values exactly.
    let tiff = api.get(&path("tiff")).await;
    assert_eq!(tiff.status(), 200);
    let tiff = tiff.bytes().await.unwrap();
    let mut decoder = tiff::decoder::Decoder::new(std::io::Cursor::new(tiff)).unwrap();
    assert_eq!(decoder.dimensions().unwrap(), (2000, 500));
    let tiff::decoder::DecodingResult::F32(north_up) = decoder.read_image().unwrap() else {
        panic!("not f32 samples");
    };
    let asc = api.get(&path("asc")).await.text().await.unwrap();
    let asc = chuteflow::encodings::esri_ascii::EsriAsciiGrid::parse(&asc).unwrap();
    for j in 0..rows {
        let stored = &values[j * cols..(j + 1) * cols];
        assert_eq!(
            &asc.values[j * cols..(j + 1) * cols],
            stored,
            "ASCII row {j}"
        );
        let line = rows - 1 - j;
        assert_eq!(
            &north_up[line * cols..(line + 1) * cols],
            stored,
            "TIFF row {j}"
        );
    }

    // 20 stalled clients of each: memory stays far below 20 × the field (4 MB) each.
    let base = server.rss_kb();
    let mut clients = Vec::new();
    for f in ["asc", "tiff"] {
        for _ in 0..20 {
            clients.push(stalled(&server, &path(f)).await);
        }
    }
    let peak = peak_rss(&server, Duration::from_millis(1500)).await;
    let growth_mb = peak.saturating_sub(base) as f64 / 1024.0;
    eprintln!(
        "RSS {} MB before, peak {} MB with 20 stalled ESRI ASCII and 20 stalled GeoTIFF downloads of a 4 MB field",
        base / 1024,
        peak / 1024
    );
    assert!(growth_mb < 30.0, "RSS grew by {growth_mb:.1} MB");
    drop(clients);
    tokio::time::sleep(Duration::from_millis(300)).await;

    // A stalled ESRI ASCII download (about 8 MB of text, more than the socket buffers take)
    // holds its field, and so the one permit: PNG and npz are refused, the same field's
    // ESRI ASCII and the streamed formats are not.
    let thickness = format!("/jobs/{id}/results/deposit?field=h&f=asc");
    let mut held = stalled(&server, &thickness).await;
    // Its answer has begun (so it holds the permit) before the others ask: a PNG asked for
    // first would take the one permit and the ASCII download would be the one refused.
    let mut head = [0u8; 12];
    tokio::time::timeout(Duration::from_secs(30), held.read_exact(&mut head))
        .await
        .expect("the stalled download answers")
        .unwrap();
    assert_eq!(
        &head, b"HTTP/1.1 200",
        "the stalled ASCII download is served"
    );
    let t = Instant::now();
    let refused = loop {
        let answer = status_of(&api, &path("png")).await;
        if answer.0 == 503 || t.elapsed() > Duration::from_secs(10) {
            break answer;
        }
        tokio::time::sleep(Duration::from_millis(50)).await;
    };
    assert_eq!(refused.0, 503, "{}", refused.2);
    assert_eq!(refused.1["content-type"], "application/problem+json");
    assert_eq!(refused.1["retry-after"], "2");
    let problem: serde_json::Value = serde_json::from_str(&refused.2).unwrap();
    assert_eq!(problem["type"], "urn:chuteflow:problem:busy", "{problem}");
    assert_eq!(status_of(&api, &path("npz")).await.0, 503);
    assert_eq!(status_of(&api, &path("asc")).await.0, 503, "another field");
    assert_eq!(status_of(&api, &thickness).await.0, 200, "the shared field");
    for f in ["npy", "f32", "tiff"] {
        assert_eq!(status_of(&api, &path(f)).await.0, 200, "{f}");
    }
    // The permit comes back when its client goes.
    drop(held);
    let t = Instant::now();
    loop {
        let (status, ..) = status_of(&api, &path("npz")).await;
        if status == 200 {
            break;
        }
        assert!(t.elapsed() < Duration::from_secs(10), "npz still {status}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert_eq!(api.get("/health").await.status(), 200);
}
