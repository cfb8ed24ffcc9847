# Benchmarks print numbers; they never assert timing. Run them with scripts/bench.sh.
