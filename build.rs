//! Rebuilds the crate when a migration is added or changed: `sqlx::migrate!` embeds the
//! `migrations/` directory at compile time, and cargo does not watch it on its own (the sqlx
//! documentation's recommended build script).
fn main() {
    println!("cargo:rerun-if-changed=migrations");
}
