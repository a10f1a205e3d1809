#!/usr/bin/env python3
"""Random-parameter soak of RotorTdb through fmpy: hundreds of points from the ranges of its
modelDescription.xml, each completed, refused at initialisation or stopped at the work bound
(`touchdown.soak`; --help for its options). Needs the FMUs of scripts/build-fmus."""
import _entry

if __name__ == "__main__":
    _entry.run("touchdown.soak")
