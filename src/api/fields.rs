//! Fields of a job (snapshots, the deposit, peak fields): every download format, streamed
//! where the format allows ([`streamed`]), bounded where it needs the whole field
//! ([`whole`]), and pictures ([`picture`]) with the options of [`query`].

pub(super) mod downloads;
pub(super) mod finest;
pub(super) mod picture;
pub(super) mod query;
pub(super) mod response;
pub(super) mod stored;
pub(super) mod streamed;
pub(super) mod whole;
