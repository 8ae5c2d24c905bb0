scenarios:
  - name: a set-up that cannot be played
    team: go-to-bal
    opponent: market
    set: {mu3: 6}
    rules: {duration: 5, noize: 0.1}
    faults:
      - {team: home, player: 9, at: 1}
    setup:
      ball: [2.0, 0.0]
      home: {1: [-0.15, 0.0], 7: [0, 0], 2: [-1.5, 0.0], 3: {at: [0.3, 0.1], heading: left}}
      away: {1: [0.5, 0.3]}
    expect:
      - eventually: goals_for > 0
