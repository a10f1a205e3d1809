//! OrbitIdentifier FMU (work in progress).
