"""Text in and out: rotation literals, the columns of a stream and their
roles, the one row reader and its formats, and writing rows (SPEC §2, §4,
§5, §11). Imports the core, never the CLI."""
