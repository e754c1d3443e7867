"""The `fuzzy` command (installed as the package `fuzzyrules_cli`)."""
