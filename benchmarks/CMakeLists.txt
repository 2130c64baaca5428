# micro-benchmarks: added as modules land
