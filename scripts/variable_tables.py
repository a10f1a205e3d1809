#!/usr/bin/env python3
"""Writes (or with --check, checks) the README's variable tables from the modelDescription.xml files (`touchdown.variable_tables`; --help for its options)."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.variable_tables")
