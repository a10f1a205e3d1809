"""touchdown's Python side: the two FMUs (RotorTdb, OrbitIdentifier) under fmpy.

Modules:

- `paths`: where the scenarios and the built FMUs are;
- `scenarios`: the reference scenarios (start values) and the sensor-noise level of an SNR;
- `fmu`: one FMU instance under fmpy (`Unit`), its variables and their start values;
- `cosim`: the coupled system, one RotorTdb feeding one or more OrbitIdentifiers, and the
  one co-simulation loop every tool runs (`System`, `couple`, `run`);
- `scoring`: the scores of docs/validation.md (accuracy, truth stretches, latency);
- `demo`: the command-line fmpy master (`touchdown-demo`, `scripts/cosim.py`);
- `ssp`: the SSP of the coupled system (`touchdown-ssp`, `scripts/build_ssp.py`);
- `study`: what-if studies on Dask (`touchdown-study`, `scripts/sweep.py`);
- `validation`: the validation study behind docs/validation.md (`touchdown-validation`);
- `bench`: the benchmarks behind docs/benchmarks.md (`touchdown-bench`, `scripts/bench`);
- `plots`: every figure: a run, a study's maps, the validation, the benchmarks, the scenarios;
- `reference`: the NumPy port of the identifier and the SciPy port of the plant;
- `variable_tables`: the README's variable tables from the modelDescription.xml files.
"""
