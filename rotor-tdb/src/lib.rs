//! RotorTdb FMU (work in progress).
