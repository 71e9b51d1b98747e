"""Command-line tools: replication, training, evaluation and benchmarks (``resgait``)."""
