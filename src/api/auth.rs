//! Bearer tokens for the routes that create and dismiss jobs (`CHUTEFLOW_TOKEN`; unset:
//! auth off). Reads stay open.
//!
//! The scheme is matched case-insensitively (RFC 7235 §2.1) and tokens are trimmed on both
//! sides. Tokens are compared as SHA-256 digests in constant time, so neither the content nor
//! the length of the configured token leaks through timing.

use axum::extract::FromRequestParts;
use axum::http::header;
use axum::http::request::Parts;
use sha2::{Digest, Sha256};

use super::AppState;
use super::error::ApiError;
use crate::config::{ConfigError, ServeArgs};

/// A token's SHA-256 digest.
pub type TokenDigest = [u8; 32];

pub fn digest(token: &str) -> TokenDigest {
    Sha256::digest(token.trim().as_bytes()).into()
}

/// Who may do what, from the configuration.
#[derive(Debug, Clone, Default)]
pub struct Access {
    /// The digest of `CHUTEFLOW_TOKEN`, if set.
    token: Option<TokenDigest>,
}

impl Access {
    /// From the configuration: an empty or blank `CHUTEFLOW_TOKEN` is an error, not "auth
    /// off".
    pub fn from_config(config: &ServeArgs) -> Result<Access, ConfigError> {
        let token = match &config.token {
            None => None,
            Some(t) if t.trim().is_empty() => {
                return Err(ConfigError {
                    var: "CHUTEFLOW_TOKEN",
                    flag: "token".into(),
                    reason: "must not be empty (unset it to turn authentication off)".into(),
                    got: format!("{t:?}"),
                });
            }
            Some(t) => Some(digest(t)),
        };
        Ok(Access { token })
    }

    /// Whether writes need a token.
    pub fn token_required(&self) -> bool {
        self.token.is_some()
    }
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

/// Extractor that succeeds when no token is configured, or the request carries the token.
pub struct Authorized;

impl FromRequestParts<AppState> for Authorized {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &AppState) -> Result<Self, ApiError> {
        let Some(expected) = &state.access().token else {
            return Ok(Authorized);
        };
        match bearer(parts) {
            Some(token) if same(&digest(token), expected) => Ok(Authorized),
            _ => Err(ApiError::Unauthorized),
        }
    }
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
}
