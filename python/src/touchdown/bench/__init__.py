"""The benchmarks behind docs/benchmarks.md (run by scripts/bench): the identifier against its
NumPy ports (`identifier`), the plant against its SciPy port (`plant`), the co-simulation
under three masters and its memory (`cosim`), and the page itself (`report`; figures in
touchdown.plots.bench). Each measurement step writes a JSON file; `cli` is the
`touchdown-bench` command that runs one of them."""
