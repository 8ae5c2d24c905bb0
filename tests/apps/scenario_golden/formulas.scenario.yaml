scenarios:
  - name: formulas that do not check
    team: market
    expect:
      - eventually: dist(robot(1) - bal) < 0.1
      - always: t_dist(ball) < 3
      - never: role(1) == strikr
      - at_end: robot(1)
      - eventually: role(1) == 2
      - always: count(opponents, dist(it) < 1) < 3
      - never: heading(1, 2) > 0
      - at_end: goals_for + dist(ball) > 0
