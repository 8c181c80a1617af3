//! Slow clients, the connection cap and errors made before routing (issue 31.3, 31.5), on
//! the real binary over raw TCP.

use crate::common;
use crate::faults_common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use faults_common::{Server, start};

fn address(server: &Server) -> String {
    server.base.trim_start_matches("http://").to_string()
}

/// Sends `request` as it is and reads the answer until the server closes (10 s at most):
/// (status, head, body).
fn raw(server: &Server, request: &[u8]) -> (u16, String, String) {
    let mut s = TcpStream::connect(address(server)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    s.write_all(request).unwrap();
    read_response(&mut s)
}

fn read_response(s: &mut TcpStream) -> (u16, String, String) {
    let mut bytes = Vec::new();
    let mut buf = [0u8; 8192];
    loop {
        match s.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => bytes.extend_from_slice(&buf[..n]),
        }
        if let Some(end) = find(&bytes, b"\r\n\r\n") {
            let head = String::from_utf8_lossy(&bytes[..end]).to_lowercase();
            let length = head
                .lines()
                .find_map(|l| l.strip_prefix("content-length:"))
                .and_then(|v| v.trim().parse::<usize>().ok());
            if length.is_some_and(|n| bytes.len() >= end + 4 + n) {
                break;
            }
        }
    }
    let text = String::from_utf8_lossy(&bytes).to_string();
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((&text, ""));
    let status = head
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    (status, head.to_lowercase(), body.to_string())
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

/// Asserts a problem+json answer with `status`.
fn assert_problem(what: &str, (status, head, body): &(u16, String, String), expected: u16) {
    assert_eq!(*status, expected, "{what}: {head}\n{body}");
    assert!(
        head.contains("content-type: application/problem+json"),
        "{what}: {head}"
    );
    let v: serde_json::Value =
        serde_json::from_str(body).unwrap_or_else(|e| panic!("{what}: {e}: {body:?}"));
    assert_eq!(v["status"], expected, "{what}: {v}");
    assert!(v["detail"].as_str().is_some_and(|d| !d.is_empty()), "{v}");
}

#[test]
fn a_client_trickling_its_headers_is_dropped_at_the_header_deadline() {
    let (_dir, db) = common::temp_db();
    let env = [
        ("CHUTEFLOW_HEADER_READ_TIMEOUT_S", "1"),
        ("CHUTEFLOW_IDLE_TIMEOUT_S", "10"),
    ];
    let server = start(&db, &env);
    let mut s = TcpStream::connect(address(&server)).unwrap();
    s.write_all(b"GET /health HTTP/1.1\r\nHost: x\r\nX-Slow: ")
        .unwrap();
    // One byte every 200 ms: progress the idle timeout sees, but no end of the headers.
    let t = Instant::now();
    let closed = loop {
        std::thread::sleep(Duration::from_millis(200));
        if s.write_all(b"a").is_err() {
            break true;
        }
        s.set_nonblocking(true).unwrap();
        let mut buf = [0u8; 64];
        let gone = matches!(s.read(&mut buf), Ok(0))
            || matches!(s.read(&mut buf), Err(e) if e.kind() != std::io::ErrorKind::WouldBlock);
        s.set_nonblocking(false).unwrap();
        if gone {
            break true;
        }
        if t.elapsed() > Duration::from_secs(5) {
            break false;
        }
    };
    assert!(closed, "still connected after {:?}", t.elapsed());
    assert!(t.elapsed() < Duration::from_secs(3), "{:?}", t.elapsed());
    // A request that is sent at once is served.
    let ok = raw(
        &server,
        b"GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
    );
    assert_eq!(ok.0, 200, "{ok:?}");
}

#[test]
fn connections_over_the_cap_get_503_and_the_open_ones_are_served() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[("CHUTEFLOW_MAX_CONNECTIONS", "3")]);
    let mut open: Vec<TcpStream> = (0..3)
        .map(|_| TcpStream::connect(address(&server)).unwrap())
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    let refused = raw(&server, b"GET /health HTTP/1.1\r\nHost: x\r\n\r\n");
    assert_problem("over the cap", &refused, 503);
    assert!(refused.1.contains("retry-after: 1"), "{}", refused.1);
    // The open connections are untouched: each is answered.
    for s in &mut open {
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        s.write_all(b"GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
            .unwrap();
        let answer = read_response(s);
        assert_eq!(answer.0, 200, "{answer:?}");
    }
    drop(open);
    // Their places free up once they have closed.
    let t = Instant::now();
    loop {
        let (status, ..) = raw(&server, b"GET /health HTTP/1.1\r\nHost: x\r\n\r\n");
        if status == 200 {
            break;
        }
        assert!(t.elapsed() < Duration::from_secs(5), "still {status}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn errors_made_before_routing_are_problem_json() {
    let (_dir, db) = common::temp_db();
    let server = start(&db, &[]);
    for line in [
        &b"GET /jobs/\xff\xfe HTTP/1.1"[..],
        b"GET /jobs?cursor=\xff HTTP/1.1",
        b"GET /jobs/x/results/deposit?field=\xff HTTP/1.1",
        b"GET /health HTTP/9.9",
        b"G\x01T /health HTTP/1.1",
    ] {
        let mut request = line.to_vec();
        request.extend_from_slice(b"\r\nHost: x\r\n\r\n");
        let what = String::from_utf8_lossy(line).to_string();
        assert_problem(&what, &raw(&server, &request), 400);
    }
    let long_target = format!("GET /{} HTTP/1.1\r\nHost: x\r\n\r\n", "a".repeat(70_000));
    assert_problem("long target", &raw(&server, long_target.as_bytes()), 414);
    let big_header = format!(
        "GET /health HTTP/1.1\r\nHost: x\r\nX-Big: {}\r\n\r\n",
        "b".repeat(100_000)
    );
    assert_problem("big header", &raw(&server, big_header.as_bytes()), 431);
    let many: String = (0..120).map(|i| format!("X-H{i}: v\r\n")).collect();
    let many = format!("GET /health HTTP/1.1\r\nHost: x\r\n{many}\r\n");
    assert_problem("many headers", &raw(&server, many.as_bytes()), 431);
    // Errors of the router were problem+json already, and still are.
    assert_problem(
        "unknown path",
        &raw(&server, b"GET /nowhere HTTP/1.1\r\nHost: x\r\n\r\n"),
        404,
    );
    assert_problem(
        "percent-encoded bytes that are not UTF-8",
        &raw(&server, b"GET /jobs/%FF%FE HTTP/1.1\r\nHost: x\r\n\r\n"),
        400,
    );
}

#[test]
fn the_new_settings_refuse_nonsense_naming_themselves() {
    for (var, value) in [
        ("CHUTEFLOW_HEADER_READ_TIMEOUT_S", "0"),
        ("CHUTEFLOW_HEADER_READ_TIMEOUT_S", "inf"),
        ("CHUTEFLOW_MAX_CONNECTIONS", "0"),
        ("CHUTEFLOW_MAX_ENCODINGS", "0"),
    ] {
        let (_dir, db) = common::temp_db();
        let (status, log) = faults_common::run_to_exit(&db, &[(var, value)]);
        let status = status.unwrap_or_else(|| panic!("{var}={value}: the server started"));
        assert!(
            !status.success() && !log.contains("panicked"),
            "{var}={value}:\n{log}"
        );
        assert!(log.contains(var), "{var}={value}: not named:\n{log}");
    }
}
