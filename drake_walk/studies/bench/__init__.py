"""Bench: `drake-walk bench`, our methods against what a Drake user would pick instead.

- `run`: `run_bench` (bench.json and bench.md), `BenchSettings`.
- `planning`, `resolution`, `simulation`: the three comparisons.
- `common`: timing, statistics and the Markdown helpers they share.
"""
