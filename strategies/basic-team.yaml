team: BasicTeam
description: >
  TeamBots' BasicTeam (Balch): roles by player number around a kick spot behind the ball and a
  back spot further behind it; players head away from a teammate that comes too close. Full
  speed always; kicks whenever it can.
let:
  kick_spot: behind(ball, opp_goal, robot_radius)
  back_spot: behind(ball, opp_goal, 5 * robot_radius)
  north_spot: back_spot + vec(0, 0.7)
  south_spot: back_spot - vec(0, 0.7)
  goalie_spot: (own_goal + ball) / 2
  crowded: dist(closest(teammates)) - robot_radius < 0.3
  away: -closest(teammates)
behaviours:
  keep_away: {move: toward(away), speed: 1}
roles:
  goalie:
    select:
      - {when: crowded, use: keep_away}
      - {when: dist(ball) > 0.5, move: toward(goalie_spot), speed: 1}
      - {when: dist(ball) > 0.1, move: toward(kick_spot), speed: 1}
      - {move: toward(ball), speed: 1}
    kick: can_kick
  backup:
    select:
      - {when: crowded, use: keep_away}
      - {when: dist(ball) > 0.5, move: toward(back_spot), speed: 1}
      - {when: dist(ball) > 0.3, move: toward(kick_spot), speed: 1}
      - {move: toward(ball), speed: 1}
    kick: can_kick
  north_wing:
    select:
      - {when: crowded, use: keep_away}
      - {when: dist(ball) > 0.5, move: toward(north_spot), speed: 1}
      - {when: dist(ball) > 0.3, move: toward(kick_spot), speed: 1}
      - {move: toward(ball), speed: 1}
    kick: can_kick
  south_wing:
    select:
      - {when: crowded, use: keep_away}
      - {when: dist(ball) > 0.5, move: toward(south_spot), speed: 1}
      - {when: dist(ball) > 0.3, move: toward(kick_spot), speed: 1}
      - {move: toward(ball), speed: 1}
    kick: can_kick
  lead:
    select:
      - {when: dist(ball) > 0.3, move: toward(kick_spot), speed: 1}
      - {move: toward(ball), speed: 1}
    kick: can_kick
assign:
  - goalie: {player: 0}
  - backup: {player: 1}
  - north_wing: {player: 2}
  - lead: {player: 3}
  - south_wing: {player: 4}
