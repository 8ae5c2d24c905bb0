# The paper's claims about its teams, as scenarios (positions as the team under test sees the
# field attacking east; robots not placed stand in the kick-off formation).
defaults:
  opponent: idle
  rules: {duration: 5, noise: 0.0}

scenarios:
  - name: market gives a stopped attacker's role to another robot within a second
    team: market
    faults:
      - {team: home, player: 3, at: 1.0}
    setup:
      ball: [0.3, 0.0]
    seeds: 3
    expect:
      - eventually: role(3) == attacker
        within: 1.0
      - eventually: holders(attacker) == 1 and stopped(3)
        within: 2.0
      - never: role(3) == attacker
        after: 1.1

  - name: the same from the east end
    team: market
    side: east
    faults:
      - {team: home, player: 3, at: 1.0}
    setup:
      ball: [0.3, 0.0]
    expect:
      - eventually: holders(attacker) == 1 and stopped(3)
        within: 2.0

  - name: static leaves a stopped attacker's role empty
    team: static
    faults:
      - {team: home, player: 3, at: 1.0}
    setup:
      ball: [0.3, 0.0]
    seeds: 3
    expect:
      - always: holders(attacker) == 0
        after: 1.1

  - name: riy's attacker is the robot closest to the ball
    team: riy
    setup:
      ball: [-0.3, 0.45]
      home: {2: [-0.4, 0.45, 0]}
    seeds: 3
    expect:
      - eventually: role(2) == attacker
        within: 0.2
      - always: holders(attacker) == 1
        after: 0.2
        until: 1.0

  - name: market's attacker shoots when the lane to goal is open
    team: market
    rules: {duration: 10, noise: 0.0}
    setup:
      ball: [0.8, 0.0]
      home: {3: [0.65, 0.0, 0]}
      away: {0: [1.2, 0.6], 1: [0.6, -0.6], 2: [0.3, 0.6], 3: [0.3, -0.6], 4: [1.0, -0.6]}
    seeds: 3
    expect:
      - eventually: goals_for >= 1
        within: 10
      - never: passes > 0
        until: 3

  - name: the goalie clears a ball at its post
    team: market
    rules: {duration: 6, noise: 0.01}
    setup:
      ball: [-1.05, 0.18]
    seeds: 3
    expect:
      - eventually: dist(ball - own_goal) > 0.6
        within: 6
      - never: goals_against > 0

  - name: with the lane to goal blocked, market's attacker still takes the ball forward
    doc: >
      The paper's pass auction would sell the ball here; ours keeps it (see docs/testing.md,
      "What the scenarios found"), but the attacker works the ball past the wall.
    team: market
    rules: {duration: 8, noise: 0.0}
    setup:
      ball: [0.45, 0.0]
      home: {3: [0.3, 0.0, 0], 2: [0.45, 0.5, 0]}
      away: {0: [1.2, 0.0], 1: [0.6, 0.0], 2: [0.6, 0.13], 3: [0.6, -0.13], 4: [1.0, -0.4]}
    seeds: 5
    rate: 0.6
    expect:
      - eventually: ball.x > 0.75
        within: 8
