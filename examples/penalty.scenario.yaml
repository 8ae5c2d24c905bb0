# From the penalty spot with only the keeper in the way, does the attacker score?
#   teamplay test examples/penalty.scenario.yaml   (or: pytest examples/)
defaults:
  opponent: go-to-ball
  rules: {duration: 10}
  setup:
    ball: [0.97, 0.05]
    home: {3: [0.75, 0.05, 0]}
    away: {1: [-0.6, 0.6], 2: [-0.6, 0.3], 3: [-0.6, -0.3], 4: [-0.6, -0.6]}
  seeds: 10
  rate: 0.3   # go-to-ball's keeper rushes out: a penalty is no sure goal

scenarios:
  - name: schema-new-hetero scores from the penalty spot
    team: schema-new-hetero
    expect:
      - eventually: goals_for >= 1
        within: 10
