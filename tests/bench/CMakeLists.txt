# benchmarks (added with the balance benchmark)
