#!/usr/bin/env python3
"""Draws the regime, accuracy, latency and confusion maps of a study from its table (`touchdown.plots.maps`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.plots.maps")
