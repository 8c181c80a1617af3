//! What OGC API – Processes asks of every server: the landing page, conformance, the process
//! list and description with its outputs, the API definition, and the health check.

pub(super) mod meta;
pub(super) mod openapi;
pub(super) mod outputs;
