"""The fuzzer: generated and mutated inputs of every kind teamplay reads (docs/reliability.md)."""
