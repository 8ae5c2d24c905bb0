"""What compiled strategies run on: the auction, each robot's memory, a `learn` step's
decisions, and the compiled team the engine plays (`team.py`)."""
