scenarios:
  - name: the chaser chases
    team: chaser.yml
    expect:
      - eventually: dist(robot(1) - ball) < 0.1
