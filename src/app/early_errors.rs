//! problem+json for the errors hyper answers itself, before any routing (issue 31.5).
//!
//! hyper refuses a request head it cannot parse with a bare response it writes itself and
//! offers no hook to change: `400` (bytes that are not ASCII in the request line, a bad
//! method, version or header), `414` (a request target too long) and `431` (headers over
//! [`super::http::MAX_HEADER_BYTES`], or too many). [`ProblemIo`] sits between hyper and the
//! socket and replaces exactly those responses, recognised by what only they are — a write
//! that starts with one of these status lines and is a whole head with `content-length: 0`
//! and no `content-type` (every response of the router has one: `crate::api`'s
//! `problemize`) — by the same status with a problem+json body.
//!
//! Not reachable, and so left as they are:
//! - a client that has not sent its headers within the header deadline, or is idle past the
//!   idle timeout: hyper (or [`super::idle`]) drops the connection without writing anything,
//!   and a client that is not sending is not reading an answer either;
//! - an HTTP/2 connection preface: hyper (HTTP/1 only here) closes without a response;
//! - a connection over the cap when [`super::http::OVERFLOW`] refusals are already in
//!   progress: closed at once, so that refusing cannot itself be flooded.

use std::io;
use std::pin::Pin;
use std::task::{Context, Poll, ready};

use axum::body::Body;
use axum::http::{Response, StatusCode};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

use crate::api::problem;

/// A problem+json response (`about:blank`) with `detail`.
pub fn problem_response(status: StatusCode, detail: &str) -> Response<Body> {
    problem(status, "about:blank", detail, None)
}

/// What a client is told for each response hyper makes itself.
fn detail(status: u16) -> Option<&'static str> {
    Some(match status {
        400 => {
            "the request line or a header could not be parsed (bytes that are not ASCII \
             in the path or query must be percent-encoded)"
        }
        414 => "the request target (path and query) is longer than this server accepts",
        431 => "the request's headers are larger than this server accepts (96 KiB, 100 headers)",
        _ => return None,
    })
}

/// The replacement of `head` if it is one of hyper's own bare error responses.
fn rewrite(head: &[u8]) -> Option<Vec<u8>> {
    // Cheap tests first: this sees every write of every response.
    if !head.starts_with(b"HTTP/1.") || !head.ends_with(b"\r\n\r\n") || head.len() > 4096 {
        return None;
    }
    let text = std::str::from_utf8(head).ok()?;
    let rest = text
        .strip_prefix("HTTP/1.1 ")
        .or_else(|| text.strip_prefix("HTTP/1.0 "))?;
    let status: u16 = rest.get(..3)?.parse().ok()?;
    let detail = detail(status)?;
    let head = text.strip_suffix("\r\n\r\n")?;
    if head.contains("\r\n\r\n") {
        return None;
    }
    let mut lines = head.split("\r\n");
    let status_line = lines.next()?;
    let headers: Vec<&str> = lines.collect();
    let named = |name: &str| {
        headers.iter().find(|l| {
            l.split_once(':')
                .is_some_and(|(k, _)| k.trim().eq_ignore_ascii_case(name))
        })
    };
    let empty = named("content-length").is_some_and(|l| l.ends_with(": 0") || l.ends_with(":0"));
    if !empty || named("content-type").is_some() {
        return None;
    }
    let code = StatusCode::from_u16(status).ok()?;
    let body = serde_json::json!({
        "type": "about:blank",
        "title": code.canonical_reason().unwrap_or("Error"),
        "status": status,
        "detail": detail,
    })
    .to_string();
    let mut out = format!("{status_line}\r\n");
    for line in &headers {
        let name = line.split_once(':').map_or("", |(k, _)| k.trim());
        if !name.eq_ignore_ascii_case("content-length") && !name.eq_ignore_ascii_case("connection")
        {
            out.push_str(line);
            out.push_str("\r\n");
        }
    }
    out.push_str(&format!(
        "content-type: {}\r\ncontent-length: {}\r\nconnection: close\r\n\r\n{body}",
        crate::api::PROBLEM_JSON,
        body.len()
    ));
    Some(out.into_bytes())
}

/// A connection whose bare error responses from hyper get problem+json bodies.
pub struct ProblemIo<T> {
    inner: T,
    /// A replacement being written: its bytes and how many have gone.
    pending: Option<(Vec<u8>, usize)>,
}

impl<T> ProblemIo<T> {
    pub fn new(inner: T) -> ProblemIo<T> {
        ProblemIo {
            inner,
            pending: None,
        }
    }
}

impl<T: AsyncWrite + Unpin> ProblemIo<T> {
    /// Writes what is left of a replacement.
    fn drain(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        while let Some((bytes, sent)) = &mut self.pending {
            if *sent == bytes.len() {
                self.pending = None;
                break;
            }
            let n = ready!(Pin::new(&mut self.inner).poll_write(cx, &bytes[*sent..]))?;
            if n == 0 {
                return Poll::Ready(Err(io::ErrorKind::WriteZero.into()));
            }
            *sent += n;
        }
        Poll::Ready(Ok(()))
    }

    /// Takes `buf` as written if it is one of hyper's bare errors (its replacement goes out
    /// instead); `None` to write it as it is.
    fn intercept(&mut self, cx: &mut Context<'_>, buf: &[u8]) -> Option<Poll<io::Result<usize>>> {
        let replacement = rewrite(buf)?;
        self.pending = Some((replacement, 0));
        Some(match self.drain(cx) {
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            _ => Poll::Ready(Ok(buf.len())),
        })
    }
}

impl<T: AsyncRead + Unpin> AsyncRead for ProblemIo<T> {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_read(cx, buf)
    }
}

impl<T: AsyncWrite + Unpin> AsyncWrite for ProblemIo<T> {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        ready!(this.drain(cx))?;
        if let Some(done) = this.intercept(cx, buf) {
            return done;
        }
        Pin::new(&mut this.inner).poll_write(cx, buf)
    }

    fn poll_write_vectored(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        ready!(this.drain(cx))?;
        let mut nonempty = bufs.iter().filter(|b| !b.is_empty());
        if let (Some(only), None) = (nonempty.next(), nonempty.next())
            && let Some(done) = this.intercept(cx, only)
        {
            return done;
        }
        Pin::new(&mut this.inner).poll_write_vectored(cx, bufs)
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        ready!(this.drain(cx))?;
        Pin::new(&mut this.inner).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        ready!(this.drain(cx))?;
        Pin::new(&mut this.inner).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::rewrite;

    #[test]
    fn rewrites_only_hypers_bare_errors() {
        let bare = b"HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\ndate: Wed, 23 Dec 2026 14:00:00 GMT\r\n\r\n";
        let out = String::from_utf8(rewrite(bare).unwrap()).unwrap();
        let (head, body) = out.split_once("\r\n\r\n").unwrap();
        assert!(head.starts_with("HTTP/1.1 400 Bad Request\r\n"), "{head}");
        assert!(head.contains("content-type: application/problem+json"));
        assert!(head.contains(&format!("content-length: {}", body.len())));
        assert!(head.contains("date: Wed"));
        let v: serde_json::Value = serde_json::from_str(body).unwrap();
        assert_eq!(v["status"], 400);
        for status in ["414 URI Too Long", "431 Request Header Fields Too Large"] {
            let bare = format!("HTTP/1.1 {status}\r\ncontent-length: 0\r\n\r\n");
            assert!(rewrite(bare.as_bytes()).is_some(), "{status}");
        }
        // Responses of the router (a content type), other statuses, bodies: untouched.
        for kept in [
            &b"HTTP/1.1 400 Bad Request\r\ncontent-type: application/problem+json\r\ncontent-length: 0\r\n\r\n"[..],
            b"HTTP/1.1 404 Not Found\r\ncontent-length: 0\r\n\r\n",
            b"HTTP/1.1 400 Bad Request\r\ncontent-length: 2\r\n\r\n{}",
            b"HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\n",
            b"\x93NUMPY",
        ] {
            assert!(rewrite(kept).is_none(), "{}", String::from_utf8_lossy(kept));
        }
    }
}
