//! Who may do what: open (no token configured), one token (`CHUTEFLOW_TOKEN`: writes need
//! it, reads stay open) or named clients (`CHUTEFLOW_TOKENS_FILE`: every route but the
//! [open ones](crate::api::routes::OPEN_ROUTES) needs a client's token; a non-admin client sees and
//! touches only its own jobs and studies, others' are 404; readers may not write, 403).
//! Setting both is a start-up error.
//!
//! The scheme is matched case-insensitively (RFC 7235 §2.1) and tokens are trimmed on both
//! sides. Tokens are compared as SHA-256 digests in constant time (every client's digest is
//! compared, without an early exit), so neither the content nor the length of a configured
//! token leaks through timing.

mod clients;

pub use clients::{Role, TokensFileError};

use axum::extract::{FromRequestParts, Request, State};
use axum::http::header;
use axum::http::request::Parts;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};

use crate::api::AppState;
use crate::api::error::ApiError;
use crate::config::{ConfigError, ServeArgs};
use clients::Client;

/// A token's SHA-256 digest.
pub type TokenDigest = [u8; 32];

pub fn digest(token: &str) -> TokenDigest {
    Sha256::digest(token.trim().as_bytes()).into()
}

/// Why the access settings are refused at start-up.
#[derive(Debug, thiserror::Error)]
pub enum AccessError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    TokensFile(#[from] TokensFileError),
}

/// Who may do what, from the configuration.
#[derive(Debug, Clone, Default)]
pub struct Access {
    mode: Mode,
}

#[derive(Debug, Clone, Default)]
enum Mode {
    /// No token configured: anyone does anything.
    #[default]
    Open,
    /// `CHUTEFLOW_TOKEN`: its digest; writes need it.
    Token(TokenDigest),
    /// `CHUTEFLOW_TOKENS_FILE`: the named clients.
    Clients(Vec<Client>),
}

impl Access {
    /// From the configuration (reads the tokens file): an empty or blank `CHUTEFLOW_TOKEN`
    /// is an error, not "auth off", and so is setting both it and a tokens file.
    pub fn from_config(config: &ServeArgs) -> Result<Access, AccessError> {
        let refuse = |var, reason: &str, got: String| ConfigError {
            var,
            flag: if var == "CHUTEFLOW_TOKEN" {
                "token"
            } else {
                "tokens-file"
            }
            .into(),
            reason: reason.into(),
            got,
        };
        let mode = match (&config.token, &config.tokens_file) {
            (Some(_), Some(file)) => Err(refuse(
                "CHUTEFLOW_TOKENS_FILE",
                "cannot be combined with CHUTEFLOW_TOKEN (give the admin an entry in the file instead)",
                file.display().to_string(),
            ))?,
            (None, None) => Mode::Open,
            (Some(t), None) if t.trim().is_empty() => Err(refuse(
                "CHUTEFLOW_TOKEN",
                "must not be empty (unset it to turn authentication off)",
                format!("{t:?}"),
            ))?,
            (Some(t), None) => Mode::Token(digest(t)),
            (None, Some(file)) => Mode::Clients(clients::read(file)?),
        };
        Ok(Access { mode })
    }

    /// Whether writes need a token.
    pub fn token_required(&self) -> bool {
        !matches!(self.mode, Mode::Open)
    }

    /// Whether reads need a token too (named clients).
    pub fn reads_need_token(&self) -> bool {
        matches!(self.mode, Mode::Clients(_))
    }

    /// The caller a request's credentials make; `None` for a request that must be refused
    /// (401): named clients and no valid token.
    fn caller(&self, parts: &Parts) -> Option<Caller> {
        let presented = bearer(parts).map(digest);
        match &self.mode {
            Mode::Open => Some(Caller::Unnamed { may_write: true }),
            Mode::Token(expected) => Some(Caller::Unnamed {
                may_write: presented.is_some_and(|p| same(&p, expected)),
            }),
            Mode::Clients(clients) => {
                let presented = presented?;
                // Every digest is compared: the time does not tell which entry matched.
                let found =
                    clients
                        .iter()
                        .fold(None, |found, c| match same(&presented, &c.digest) {
                            true => Some(c),
                            false => found,
                        })?;
                Some(Caller::Client {
                    name: found.name.clone(),
                    role: found.role,
                })
            }
        }
    }
}

/// The client a request comes from, as far as access goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Caller {
    /// No tokens file: sees everything; writes when no token is configured or the request
    /// carries `CHUTEFLOW_TOKEN`. What it submits has no owner.
    Unnamed { may_write: bool },
    /// A client of the tokens file.
    Client { name: String, role: Role },
}

impl Caller {
    /// The owner recorded for what this caller submits.
    pub fn owner(&self) -> Option<&str> {
        match self {
            Caller::Client { name, .. } => Some(name),
            Caller::Unnamed { .. } => None,
        }
    }

    /// Whether this caller sees a job or study of `owner` (others' answer 404).
    pub fn sees(&self, owner: Option<&str>) -> bool {
        match self {
            Caller::Unnamed { .. } => true,
            Caller::Client {
                role: Role::Admin, ..
            } => true,
            Caller::Client { name, .. } => owner == Some(name.as_str()),
        }
    }

    /// The owner a listing is limited to: a non-admin client's own name.
    pub fn scope(&self) -> Option<&str> {
        match self {
            Caller::Client { name, role } if *role != Role::Admin => Some(name),
            _ => None,
        }
    }

    /// Fails unless this caller may create and dismiss: 401 without the token, 403 for a
    /// reader.
    fn require_write(&self) -> Result<(), ApiError> {
        match self {
            Caller::Unnamed { may_write: true } => Ok(()),
            Caller::Unnamed { may_write: false } => Err(ApiError::Unauthorized),
            Caller::Client { role, .. } if *role >= Role::Submitter => Ok(()),
            Caller::Client { name, role } => Err(ApiError::Forbidden(format!(
                "client {name:?} is a {}: it may read its own jobs and studies, not create or dismiss them",
                role.as_str()
            ))),
        }
    }
}

impl FromRequestParts<AppState> for Caller {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        state.access().caller(parts).ok_or(ApiError::Unauthorized)
    }
}

/// Extractor for the routes that create and dismiss: a caller allowed to write (401 or
/// 403 otherwise).
pub struct Writer(pub Caller);

impl FromRequestParts<AppState> for Writer {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        let caller = Caller::from_request_parts(parts, state).await?;
        caller.require_write()?;
        Ok(Writer(caller))
    }
}

/// Middleware on every route but the open ones: with named clients, a request without a
/// client's token is refused (401) before its handler runs, whether or not the handler
/// looks at the caller.
pub async fn gate(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let (parts, body) = request.into_parts();
    if state.access().caller(&parts).is_none() {
        return ApiError::Unauthorized.into_response();
    }
    next.run(Request::from_parts(parts, body)).await
}

/// The credentials of a request: `Authorization: <scheme> <token>` with a Bearer scheme in
/// any case.
fn bearer(parts: &Parts) -> Option<&str> {
    let value = parts
        .headers
        .get(header::AUTHORIZATION)?
        .to_str()
        .ok()?
        .trim();
    let (scheme, token) = value.split_once([' ', '\t'])?;
    scheme
        .eq_ignore_ascii_case("bearer")
        .then(|| token.trim())
        .filter(|t| !t.is_empty())
}

/// Compares two digests without an early exit.
fn same(a: &TokenDigest, b: &TokenDigest) -> bool {
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compares_digests_of_trimmed_tokens() {
        assert!(same(&digest("secret"), &digest(" secret\t")));
        assert!(!same(&digest("secret"), &digest("secreT")));
        assert!(!same(&digest("secret"), &digest("secret2")));
        assert!(!same(&digest(""), &digest("x")));
    }

    #[test]
    fn clients_see_their_own() {
        let client = |name: &str, role| Caller::Client {
            name: name.into(),
            role,
        };
        let alice = client("alice", Role::Submitter);
        assert!(alice.sees(Some("alice")));
        assert!(!alice.sees(Some("bob")));
        assert!(!alice.sees(None), "rows without owner are for admins");
        assert_eq!(alice.scope(), Some("alice"));
        let admin = client("ops", Role::Admin);
        assert!(admin.sees(Some("bob")) && admin.sees(None));
        assert_eq!(admin.scope(), None);
        assert!(matches!(
            client("eve", Role::Reader).require_write(),
            Err(ApiError::Forbidden(_))
        ));
        assert!(matches!(
            Caller::Unnamed { may_write: false }.require_write(),
            Err(ApiError::Unauthorized)
        ));
    }
}
