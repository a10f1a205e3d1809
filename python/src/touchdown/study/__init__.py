"""What-if studies of the coupled system on Dask: study files and their points (`spec`), the
results table (`table`), the run on a Dask cluster with a pluggable point runner (`engine`)
and the command line (`cli`: `touchdown-study`, `scripts/sweep.py`, `scripts/study`). The
maps are drawn by touchdown.plots.maps."""
