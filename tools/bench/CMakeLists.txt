# quv-bench: Google Benchmark figures
