//! Callbacks to `https://` subscribers (subscribers on other machines): told over TLS when
//! the server trusts the subscriber's certificate authority (`CHUTEFLOW_CALLBACK_CA_FILE`),
//! and not told at all when it does not (no fall-back to plain HTTP, no unverified TLS).

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use serde_json::json;
use tokio::net::TcpListener;
use tokio::sync::mpsc;
use tokio_rustls::TlsAcceptor;
use tokio_rustls::rustls::{self, pki_types::PrivateKeyDer};

use crate::callbacks::{Callback, answer, next};
use crate::common::{config, small_scenario, spawn, temp_db};

/// A certificate for `localhost` (self-signed: its own authority) as PEM, and a TLS
/// listener on 127.0.0.1 presenting it that reports every POST it answers.
async fn tls_listener() -> (String, SocketAddr, mpsc::UnboundedReceiver<Callback>) {
    let certified = rcgen::generate_simple_self_signed(vec!["localhost".to_string()]).unwrap();
    let pem = certified.cert.pem();
    let key = PrivateKeyDer::Pkcs8(certified.signing_key.serialize_der().into());
    #[allow(deprecated)] // ring, as the server's own TLS uses
    let provider = Arc::new(rustls::crypto::ring::default_provider());
    let server = rustls::ServerConfig::builder_with_provider(provider)
        .with_safe_default_protocol_versions()
        .unwrap()
        .with_no_client_auth()
        .with_single_cert(vec![certified.cert.der().clone()], key)
        .unwrap();
    let acceptor = TlsAcceptor::from(Arc::new(server));
    let listener = TcpListener::bind("127.0.0.1:0").await.unwrap();
    let address = listener.local_addr().unwrap();
    let (tx, rx) = mpsc::unbounded_channel();
    tokio::spawn(async move {
        while let Ok((stream, _)) = listener.accept().await {
            let (tx, acceptor) = (tx.clone(), acceptor.clone());
            tokio::spawn(async move {
                let Ok(tls) = acceptor.accept(stream).await else {
                    return; // the client refused our certificate
                };
                if let Some(callback) = answer(tls).await {
                    let _ = tx.send(callback);
                }
            });
        }
    });
    (pem, address, rx)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn https_subscribers_are_told_when_their_authority_is_trusted() {
    let (pem, address, mut rx) = tls_listener().await;
    let port = address.port();
    let dir = tempfile::tempdir().unwrap();
    let ca_file = dir.path().join("ca.pem");
    std::fs::write(&ca_file, &pem).unwrap();
    let body = json!({
        "inputs": small_scenario(),
        "subscriber": { "successUri": format!("https://localhost:{port}/success") },
    });

    // Trusted: the success is told over TLS.
    let (_db_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.callback_hosts = vec![format!("localhost:{port}")];
    cfg.callback_ca_file = Some(ca_file.clone());
    let app = spawn(cfg).await;
    let id = app.execute_ok(&body).await;
    app.wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    let (path, info) = next(&mut rx).await;
    assert_eq!(
        (path.as_str(), info["jobID"].as_str()),
        ("/success", Some(id.as_str()))
    );
    app.stop().await;

    // Not trusted (the public roots only): the handshake fails and nothing is told.
    let (_db_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.callback_hosts = vec![format!("localhost:{port}")];
    let app = spawn(cfg).await;
    let id = app.execute_ok(&body).await;
    app.wait_status(&id, "successful", Duration::from_secs(60))
        .await;
    tokio::time::sleep(Duration::from_secs(2)).await;
    assert!(
        rx.try_recv().is_err(),
        "an untrusted certificate gets no callback"
    );
    app.stop().await;

    // A CA file that holds no certificate is refused at start-up.
    std::fs::write(&ca_file, "not a certificate").unwrap();
    let (_db_dir, db) = temp_db();
    let mut cfg = config(&db);
    cfg.callback_hosts = vec![format!("localhost:{port}")];
    cfg.callback_ca_file = Some(ca_file);
    let refused = chuteflow::app::Application::build(cfg).await;
    let message = format!("{:#}", refused.err().expect("refused"));
    assert!(message.contains("CHUTEFLOW_CALLBACK_CA_FILE"), "{message}");
}
