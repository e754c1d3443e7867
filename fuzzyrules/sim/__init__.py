"""The closed-loop simulator: scenarios (`scenario`, TOML), targets, noise, the lockstep loop of N robots
(`loop.simulate`), metrics, statistics and random scenario families. Stands on the package's face
(`fuzzyrules.load`, `fuzzyrules.compile`), `control`, `robot` and `shipped`."""
