//! Orbit-response identification (work in progress).
#![forbid(unsafe_code)]
