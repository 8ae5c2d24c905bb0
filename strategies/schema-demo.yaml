team: SchemaDemo
description: >
  TeamBots' SchemaDemo (Balch): motor schemas selected by one bit, behind the ball or not.
  The goalie falls back to its goal once behind the ball; the others go for the sweet spot.
  Kicks whenever it can.
extends: base/schemas.yaml
roles:
  goalie:
    select:
      - when: not behind_ball
        use: get_behind_ball
      - use: move_to_backfield
    kick: can_kick
  player:
    select:
      - when: not behind_ball
        use: get_behind_ball
      - use: move_to_ball
    kick: can_kick
assign:
  - goalie: {player: 0}
  - player: {rest: true}
