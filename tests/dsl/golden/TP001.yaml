team: Example
team: Twice
