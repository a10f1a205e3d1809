#!/usr/bin/env python3
"""Co-simulates RotorTdb -> OrbitIdentifier under fmpy, writes the run's CSV and plots (`touchdown.demo`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.demo")
