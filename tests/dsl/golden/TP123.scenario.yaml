scenarios:
  - name: a crowded spot
    team: chaser.yaml
    setup:
      home: {1: [-0.5, 0.0], 2: [-0.45, 0.0]}
    expect:
      - eventually: dist(robot(1) - ball) < 0.1
