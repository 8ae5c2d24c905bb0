# What defines each TeamBots team, as scenarios.
defaults:
  opponent: idle
  rules: {duration: 6, noise: 0.0}
  seeds: 2

scenarios:
  - name: go-to-ball sends every robot to the ball, its goalie too
    team: go-to-ball
    setup:
      ball: [-0.2, 0.4]
    expect:
      - eventually: dist(robot(1) - ball) < 0.3 and dist(robot(2) - ball) < 0.3
        within: 4
      - eventually: robot(0).x > -0.9
        within: 4

  - name: aik-homog's goalie keeps to its goal while the others attack
    team: aik-homog
    setup:
      ball: [0.2, 0.0]
    expect:
      - always: dist(robot(0) - own_goal) < 0.35
      - eventually: dist(robot(closest_robot(ball)) - ball) < 0.1
        within: 3

  - name: schema-demo's goalie never leaves its goal, even with the ball near
    team: schema-demo
    setup:
      ball: [-0.95, 0.25]
    expect:
      - always: robot(0).x < -0.95

  - name: schema-new-hetero's goalie goes for a ball it is closest to and behind
    team: schema-new-hetero
    setup:
      ball: [-0.95, 0.25]
    expect:
      - eventually: dist(robot(0) - ball) < 0.12
        within: 3

  - name: basic-team's goalie stands between its goal and the ball
    team: basic-team
    setup:
      ball: [-0.4, -0.3]
    expect:
      - eventually: dist(robot(0) - (own_goal + ball) / 2) < 0.1
        within: 4

  - name: the same from the east end
    team: basic-team
    side: east
    setup:
      ball: [-0.4, -0.3]
    expect:
      - eventually: dist(robot(0) - (own_goal + ball) / 2) < 0.1
        within: 4

  - name: dteam's forward parks at the opponents' goalie
    team: dteam
    setup:
      ball: [-0.6, 0.3]
    expect:
      - eventually: dist(robot(2) - opponent(0)) < 0.2
        within: 6

  - name: dteam's goalie stays in its box beside its goal while the ball is in front of it
    team: dteam
    setup:
      ball: [-0.3, 0.3]
    expect:
      - eventually: robot(0).x < -1.28 and abs(robot(0).y) < 0.26
        within: 2
      - at_end: robot(0).x < -1.25

  - name: dave-hetero-g marks the opponents nearest its markers, one each
    team: dave-hetero-g
    setup:
      ball: [-0.6, 0.0]
      away:
        1: [-0.5, 0.4]
        2: [-0.5, -0.4]
        4: [-0.3, 0.0]
    expect:
      - eventually: >-
          dist(robot(2) - opponent(1)) < 0.3 and dist(robot(4) - opponent(2)) < 0.3
          and dist(robot(1) - opponent(4)) < 0.3
        within: 5

  - name: dave-hetero-g's goalie follows the ball's y on its goal line
    team: dave-hetero-g
    setup:
      ball: [-0.8, -0.2]
    expect:
      - eventually: robot(0).x < -1.25 and abs(robot(0).y + 0.2) < 0.05
        within: 3
