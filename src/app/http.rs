//! The HTTP accept loop (issue 31.3): hyper's HTTP/1 connections, served by hand because
//! `axum::serve` exposes neither a header-read deadline nor a cap on connections.
//!
//! - **Header deadline.** Each request's head (request line and headers) must arrive within
//!   `CHUTEFLOW_HEADER_READ_TIMEOUT_S` (hyper's `header_read_timeout`), however slowly the
//!   bytes trickle in; the idle timeout ([`super::idle`]) cannot see such a client, since
//!   every byte is progress. The deadline also bounds a kept-alive connection waiting for its
//!   next request.
//! - **Connection cap.** At most `CHUTEFLOW_MAX_CONNECTIONS` connections are served; one more
//!   is answered `503` problem+json with `Retry-After` and closed ([`refuse`]); open
//!   connections are untouched. Those refusals are bounded too ([`OVERFLOW`]): past them a
//!   connection is closed at once.
//! - **Errors before routing** get problem+json bodies ([`super::early_errors`]).
//! - **Graceful shutdown** as `axum::serve` did it: the stop token ends accepting, each
//!   connection finishes its request in progress, and [`serve`] returns once all have closed.

use std::convert::Infallible;
use std::sync::Arc;
use std::time::Duration;

use axum::Router;
use axum::body::Body;
use axum::http::{HeaderValue, Request, Response, StatusCode, header};
use hyper::body::Incoming;
use hyper::server::conn::http1;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use tokio::sync::Semaphore;
use tokio_util::sync::CancellationToken;

use super::early_errors::{self, ProblemIo};
use super::idle::{IdleListener, IdleStream};

/// Largest request head (request line and headers) accepted; 431 above. Above hyper's
/// longest request target (64 KiB), so that a target too long gets its own 414.
pub const MAX_HEADER_BYTES: usize = 96 * 1024;
/// Largest buffer of a connection, each way: a request head must fit (so above
/// [`MAX_HEADER_BYTES`]); a response's body pieces queue up to this before hyper stops
/// asking for more (hyper's default, 400 KiB, is most of what a stalled download holds).
pub const MAX_BUF_BYTES: usize = 128 * 1024;
/// Most connections refused with a 503 at the same time (each for at most
/// [`REFUSAL_DEADLINE`]); past that, connections over the cap are closed unanswered.
pub const OVERFLOW: usize = 64;
/// How long a connection over the cap has to send its request head before its 503.
const REFUSAL_DEADLINE: Duration = Duration::from_secs(2);
/// Seconds a client refused for the cap is asked to wait.
const RETRY_AFTER_S: u32 = 1;

/// The settings of the accept loop.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    pub header_read_timeout: Duration,
    pub max_connections: usize,
}

/// Serves `router` on `listener` until `stop` is cancelled, then waits for the open
/// connections to finish.
pub async fn serve(
    mut listener: IdleListener,
    router: Router,
    settings: Settings,
    stop: CancellationToken,
) -> std::io::Result<()> {
    let open = Arc::new(Semaphore::new(settings.max_connections));
    let overflow = Arc::new(Semaphore::new(OVERFLOW));
    let mut builder = http1::Builder::new();
    builder
        .timer(TokioTimer::new())
        .header_read_timeout(settings.header_read_timeout)
        .max_header_size(MAX_HEADER_BYTES)
        .max_buf_size(MAX_BUF_BYTES);
    loop {
        let (stream, peer) = tokio::select! {
            accepted = axum::serve::Listener::accept(&mut listener) => accepted,
            () = stop.cancelled() => break,
        };
        match open.clone().try_acquire_owned() {
            Ok(permit) => {
                let builder = builder.clone();
                let router = router.clone();
                let stop = stop.clone();
                tokio::spawn(async move {
                    connection(&builder, stream, router, stop).await;
                    drop(permit);
                });
            }
            Err(_) => match overflow.clone().try_acquire_owned() {
                Ok(permit) => {
                    tracing::warn!(
                        %peer,
                        max = settings.max_connections,
                        "connection refused: CHUTEFLOW_MAX_CONNECTIONS reached"
                    );
                    tokio::spawn(async move {
                        refuse(stream, settings.max_connections).await;
                        drop(permit);
                    });
                }
                Err(_) => drop(stream),
            },
        }
    }
    // Every connection holds a permit until it has closed.
    let all = u32::try_from(settings.max_connections).unwrap_or(u32::MAX);
    let _ = open.acquire_many(all).await;
    Ok(())
}

/// Serves one connection until it closes, or, once `stop` is cancelled, until its request in
/// progress is answered.
async fn connection(
    builder: &http1::Builder,
    stream: IdleStream,
    router: Router,
    stop: CancellationToken,
) {
    let io = TokioIo::new(ProblemIo::new(stream));
    let conn = builder.serve_connection(io, TowerToHyperService::new(router));
    tokio::pin!(conn);
    let result = tokio::select! {
        result = conn.as_mut() => result,
        () = stop.cancelled() => {
            conn.as_mut().graceful_shutdown();
            conn.await
        }
    };
    if let Err(e) = result {
        // Header deadline, idle timeout, a client gone mid-response: the client's doing.
        tracing::debug!(error = %e, "connection closed");
    }
}

/// Answers a connection over the cap: 503 problem+json with `Retry-After`, then closes.
async fn refuse(stream: IdleStream, max_connections: usize) {
    let io = TokioIo::new(ProblemIo::new(stream));
    let service = hyper::service::service_fn(move |_: Request<Incoming>| async move {
        Ok::<_, Infallible>(over_cap(max_connections))
    });
    let conn = http1::Builder::new()
        .timer(TokioTimer::new())
        .header_read_timeout(REFUSAL_DEADLINE)
        .max_header_size(MAX_HEADER_BYTES)
        .keep_alive(false)
        .serve_connection(io, service);
    let _ = tokio::time::timeout(2 * REFUSAL_DEADLINE, conn).await;
}

/// The 503 of a connection over the cap.
fn over_cap(max_connections: usize) -> Response<Body> {
    let detail = format!(
        "the server has {max_connections} connections open (CHUTEFLOW_MAX_CONNECTIONS); retry later"
    );
    let mut response = early_errors::problem_response(StatusCode::SERVICE_UNAVAILABLE, &detail);
    let h = response.headers_mut();
    h.insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_S));
    h.insert(header::CONNECTION, HeaderValue::from_static("close"));
    response
}
