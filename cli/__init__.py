"""The `teamplay` command line: one module per command."""
