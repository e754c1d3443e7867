"""Studies: large paired sweeps of the simulator (`fuzzy sweep`), above `fuzzyrules.sim`.

spec (the TOML file) -> plan (sources, conditions, variants, chunks) -> execute (in process or on Dask;
task.run_into runs a chunk, runs.run_chunk, and writes its file) -> store (a chunk file each, runs.parquet)
-> summary, figures, manifest; engine ties them together, compare is `fuzzy compare` as a preset.
Imports dask, distributed and pyarrow: only the commands that run studies import this package.
"""
