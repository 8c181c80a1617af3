//! The tokens file (`CHUTEFLOW_TOKENS_FILE`): the named clients of the multi-user mode, each
//! with a token and a role.
//!
//! ```json
//! [
//!   { "name": "alice", "token_sha256": "<64 hex digits>", "role": "submitter" },
//!   { "name": "ops",   "token": "a long random string",  "role": "admin" }
//! ]
//! ```
//!
//! A token is given either in plain (`token`) or as the hex SHA-256 of the trimmed token
//! (`token_sha256`, so the file need not hold secrets). One name may have several entries
//! (e.g. a submitter token and a reader token for alice's dashboards): jobs belong to the
//! name. Two entries may not share a token. Every mistake is reported with the file's line.

use std::path::Path;

use serde::Deserialize;

use super::{TokenDigest, digest};

/// What a client may do. Readers read; submitters also create and dismiss; both see only
/// their own jobs and studies. Admins see and dismiss everything.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    Reader,
    Submitter,
    Admin,
}

impl Role {
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Reader => "reader",
            Role::Submitter => "submitter",
            Role::Admin => "admin",
        }
    }
}

/// One entry of the tokens file.
#[derive(Debug, Clone, PartialEq)]
pub struct Client {
    pub name: String,
    pub role: Role,
    pub digest: TokenDigest,
}

/// An entry as written (then checked into a [`Client`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    name: String,
    token: Option<String>,
    token_sha256: Option<String>,
    role: Role,
}

/// Longest client name (names appear in job statuses and the `owner` filter).
const MAX_NAME: usize = 100;

impl TryFrom<Entry> for Client {
    type Error = String;

    fn try_from(e: Entry) -> Result<Client, String> {
        let name = e.name.trim();
        if name.is_empty() || name.len() > MAX_NAME || name.chars().any(char::is_control) {
            return Err(format!(
                "name {:?} must be 1 to {MAX_NAME} characters without control characters",
                e.name
            ));
        }
        let digest = match (e.token, e.token_sha256) {
            (Some(t), None) if !t.trim().is_empty() => digest(&t),
            (Some(_), None) => return Err(format!("client {name:?}: the token is empty")),
            (None, Some(hex)) => from_hex(&hex).ok_or_else(|| {
                format!(
                    "client {name:?}: token_sha256 must be 64 hex digits (the SHA-256 of the token)"
                )
            })?,
            _ => {
                return Err(format!(
                    "client {name:?} needs exactly one of token and token_sha256"
                ));
            }
        };
        Ok(Client {
            name: name.to_string(),
            role: e.role,
            digest,
        })
    }
}

/// The line (from 1) on which each entry of a well-formed JSON array of objects starts.
fn entry_lines(text: &str) -> Vec<usize> {
    let (mut lines, mut line, mut depth) = (Vec::new(), 1, 0usize);
    let (mut in_string, mut escaped) = (false, false);
    for c in text.chars() {
        match c {
            '\n' => line += 1,
            _ if in_string => {
                (in_string, escaped) = match (escaped, c) {
                    (true, _) => (true, false),
                    (false, '\\') => (true, true),
                    (false, '"') => (false, false),
                    _ => (true, false),
                }
            }
            '"' => in_string = true,
            '{' | '[' => {
                if c == '{' && depth == 1 {
                    lines.push(line);
                }
                depth += 1;
            }
            '}' | ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    lines
}

/// A 32-byte digest from 64 hex digits.
fn from_hex(hex: &str) -> Option<TokenDigest> {
    let hex = hex.trim().as_bytes();
    if hex.len() != 64 {
        return None;
    }
    let mut out = [0u8; 32];
    for (byte, pair) in out.iter_mut().zip(hex.chunks_exact(2)) {
        let text = std::str::from_utf8(pair).ok()?;
        *byte = u8::from_str_radix(text, 16).ok()?;
    }
    Some(out)
}

/// Why a tokens file is refused.
#[derive(Debug, thiserror::Error)]
pub enum TokensFileError {
    #[error("CHUTEFLOW_TOKENS_FILE {path}: cannot be read: {error}")]
    Read { path: String, error: std::io::Error },
    #[error("CHUTEFLOW_TOKENS_FILE {path}: line {line}, column {column}: {message}")]
    At {
        path: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("CHUTEFLOW_TOKENS_FILE {path}: line {line}: {message}")]
    Entry {
        path: String,
        line: usize,
        message: String,
    },
    #[error("CHUTEFLOW_TOKENS_FILE {path}: {message}")]
    Whole { path: String, message: String },
}

/// Reads and checks the tokens file.
pub fn read(path: &Path) -> Result<Vec<Client>, TokensFileError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|error| TokensFileError::Read {
        path: shown.clone(),
        error,
    })?;
    parse(&text).map_err(|e| match e {
        Problem::At(e) => TokensFileError::At {
            path: shown,
            line: e.line(),
            column: e.column(),
            message: strip_position(&e.to_string()),
        },
        Problem::Entry(line, message) => TokensFileError::Entry {
            path: shown,
            line,
            message,
        },
        Problem::Whole(message) => TokensFileError::Whole {
            path: shown,
            message,
        },
    })
}

enum Problem {
    /// Not the JSON expected, where serde_json says.
    At(serde_json::Error),
    /// An entry that makes no sense, by the line it starts on.
    Entry(usize, String),
    Whole(String),
}

/// serde_json's message without its own " at line L column C" (the error names them first).
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

fn parse(text: &str) -> Result<Vec<Client>, Problem> {
    let entries: Vec<Entry> = serde_json::from_str(text).map_err(Problem::At)?;
    let lines = entry_lines(text);
    let line = |i: usize| lines.get(i).copied().unwrap_or(1);
    let clients = entries
        .into_iter()
        .enumerate()
        .map(|(i, e)| Client::try_from(e).map_err(|m| Problem::Entry(line(i), m)))
        .collect::<Result<Vec<Client>, Problem>>()?;
    if clients.is_empty() {
        return Err(Problem::Whole(
            "lists no clients (a JSON array of {\"name\", \"token\" or \"token_sha256\", \"role\"})"
                .into(),
        ));
    }
    for (i, a) in clients.iter().enumerate() {
        if let Some(j) = clients[..i].iter().position(|b| b.digest == a.digest) {
            return Err(Problem::Entry(
                line(i),
                format!(
                    "client {:?} has the same token as {:?} (line {})",
                    a.name,
                    clients[j].name,
                    line(j)
                ),
            ));
        }
    }
    Ok(clients)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("clients.json");
        std::fs::write(&path, text).unwrap();
        read(&path).unwrap_err().to_string()
    }

    #[test]
    fn reads_plain_and_hashed_tokens() {
        let hex: String = digest("s3cret")
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        let text = format!(
            r#"[{{"name": "alice", "token": " bob-is-not-alice ", "role": "submitter"}},
                {{"name": "ops", "token_sha256": "{}", "role": "admin"}}]"#,
            hex.to_uppercase()
        );
        let Ok(clients) = parse(&text) else {
            panic!("parses")
        };
        assert_eq!(clients[0].digest, digest("bob-is-not-alice"));
        assert_eq!(clients[1].digest, digest("s3cret"));
        assert_eq!(clients[1].role, Role::Admin);
    }

    #[test]
    fn mistakes_name_their_line() {
        let text = "[\n {\"name\": \"a\", \"token\": \"x\", \"role\": \"reader\"},\n {\"name\": \"b\", \"token\": \"y\", \"role\": \"boss\"}\n]";
        let e = error(text);
        assert!(e.contains("line 3"), "{e}");
        assert!(e.contains("boss"), "{e}");
        let text = "[\n {\"name\": \"a\", \"token\": \"x\", \"role\": \"reader\"},\n\n {\"name\": \"b\", \"role\": \"admin\"}\n]";
        let e = error(text);
        assert!(e.contains("line 4") && e.contains("exactly one of"), "{e}");
        let text = "[{\"name\": \"a\", \"token\": \"x\", \"role\": \"reader\"},\n {\"name\": \"{\\\"[\", \"role\": \"admin\"}]";
        let e = error(text);
        assert!(e.contains("line 2") && e.contains("exactly one of"), "{e}");
        let e = error("[{\"name\": \"a\", \"token_sha256\": \"abc\", \"role\": \"admin\"}]");
        assert!(e.contains("line 1") && e.contains("64 hex"), "{e}");
        let e = error("[{\"name\": \"a\", \"token\": \"x\", \"role\": \"admin\", \"extra\": 1}]");
        assert!(e.contains("unknown field"), "{e}");
        let e = error("[]");
        assert!(e.contains("no clients"), "{e}");
        let e = error(
            "[{\"name\": \"a\", \"token\": \"x\", \"role\": \"admin\"},\n{\"name\": \"b\", \"token\": \"x \", \"role\": \"reader\"}]",
        );
        assert!(e.contains("line 2") && e.contains("same token"), "{e}");
        assert!(error("[{\"name\": \"a\", \"token\": \"x\"").contains("line 1"));
    }
}
