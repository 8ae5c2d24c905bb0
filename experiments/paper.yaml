# The paper's experiments: Table 1, Fig. 5 (the learning curve) and Fig. 6 (where the
# opponents stand). `teamplay reproduce` reads this file; `teamplay reproduce FILE` reads
# another one written the same way (docs/learning.md, "Experiment files").
name: paper
description: >
  Train both learning teams against the training opponents in turn, then play the grid team
  against each of Table 1's five opponents, half of the matches from each end.
seed: 1                       # training seed; evaluation seeds are seed*1000+1, +2, ...
training:
  teams: [market-ql, market-ql-grid]
  against: [schema-new-hetero, aik-homog, riy, market]
  matches: 500                # per team
evaluation:
  team: market-ql-grid        # played with the model trained above (or the shipped one)
  against: [schema-new-hetero, aik-homog, riy, market, market-ql]
  matches: 90                 # per opponent, each seed from both ends
  cells: true                 # count the opponents' robot-time in each of the 12 cells
published:                    # the paper's own figures, printed beside ours
  source: "Market-driven and reinforcement-learning role assignment in robot soccer"
  table:                      # Table 1: played, won, drawn, lost, goals for, goals against
    schema-new-hetero: [90, 60, 28, 2, 163, 19]
    aik-homog: [90, 78, 9, 3, 203, 38]
    riy: [90, 50, 40, 0, 81, 5]
    market: [90, 36, 48, 6, 56, 15]
    market-ql: [90, 33, 50, 7, 53, 17]
  cells:                      # Fig. 6: percent of time per cell, rows and columns as printed
    - [2.31, 3.99, 3.95, 4.74]
    - [4.17, 13.68, 16.66, 37.71]
    - [1.26, 3.80, 4.03, 3.70]
  labels: {table: Table 1, curve: Fig. 5, cells: Fig. 6}
