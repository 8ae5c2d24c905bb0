"""The strategy language alone: load, parse, check, compile, and the runtime it compiles to."""
