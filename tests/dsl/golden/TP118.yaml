team: Example
behaviours:
  clear:
    use: attack_ball
  attack_ball:
    select:
      - when: dist(ball) < 0.2
        move: toward(ball)
      - use: clear
roles:
  chase: {use: clear}
assign:
  - chase: {rest: true}
