team: GoToBall
description: >
  TeamBots' simplest team (Balch): every robot steers straight at the ball at full speed and
  kicks whenever it can.
roles:
  chase:
    move: toward(ball)
    kick: can_kick
assign:
  - chase: {rest: true}
