//! Job queue and solver workers.
