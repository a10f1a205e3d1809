//! Rotor–touchdown-bearing model (work in progress).
#![forbid(unsafe_code)]
