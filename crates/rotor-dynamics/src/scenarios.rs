//! Reference scenarios (filled in later).
