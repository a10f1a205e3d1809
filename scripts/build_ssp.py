#!/usr/bin/env python3
"""Builds an SSP of the coupled system for a scenario, and runs it with fmpy.ssp (`touchdown.ssp`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.ssp")
