"""The stream engine: a run over rows (reading in chunks, workers, the
plan of steps a command applies, association of two streams, evaluation),
between io/ (text in and out) and cli/ (one thin module a command)."""
