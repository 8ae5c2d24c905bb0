team: SchemaNewHetero
description: >
  TeamBots' SchemaNewHetero (Balch): a state of three bits (closest to the ball, near the ball,
  behind the ball) selects a motor-schema assemblage from a table; the goalie has its own table.
  Kicks only from behind the ball.
extends: base/schemas.yaml
let:
  state: 4*(if closest_to_ball then 1 else 0) + 2*(if near_ball then 1 else 0) + (if behind_ball then 1 else 0)
roles:
  goalie:
    table:
      state: state
      actions: [get_behind_ball, move_to_backfield, get_behind_ball, move_to_backfield,
                get_behind_ball, move_to_ball, get_behind_ball, move_to_ball]
    kick: can_kick and behind_ball
  player:
    table:
      state: state
      actions: [get_behind_ball, move_to_ball, get_behind_ball, move_to_ball,
                get_behind_ball, move_to_ball, get_behind_ball, move_downfield]
    kick: can_kick and behind_ball
assign:
  - goalie: {player: 0}
  - player: {rest: true}
