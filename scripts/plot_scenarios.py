#!/usr/bin/env python3
"""Runs the RotorTdb reference scenarios and writes docs/scenarios.md and its plots (`touchdown.plots.scenarios`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.plots.scenarios")
