# Benchmark programs (never tests): each warms up, repeats, reports medians and
# times a peer beside the fast path. Results are JSON lines on stdout.
