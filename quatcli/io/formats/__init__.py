"""Input formats other than delimited rows, each a reader strategy that
yields the same blocks of (line number, text) rows as the row reader."""
