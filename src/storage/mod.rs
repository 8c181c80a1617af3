//! SQLite persistence (sqlx).
