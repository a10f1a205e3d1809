#!/usr/bin/env python3
"""Compares the plant's slip-implicit steps with the all-explicit integration and writes docs/model/implicit_slip.json and .png (`touchdown.plots.implicit_slip`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.plots.implicit_slip")
