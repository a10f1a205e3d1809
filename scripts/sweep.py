#!/usr/bin/env python3
"""Runs a what-if study (a TOML study file) on Dask, resumably, into one table (`touchdown.study.cli`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.study.cli")
