"""Reference ports of the two models, written from the Rust sources: the OrbitIdentifier
algorithm in NumPy (`orbit_id_numpy`) and the RotorTdb plant equations in SciPy
(`rotor_scipy`). See README.md beside this file."""
