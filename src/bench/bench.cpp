// (to be written: benchmarks)
