#!/usr/bin/env python3
"""Regenerates docs/validation.md and its plots (`touchdown.validation.cli`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.validation.cli")
