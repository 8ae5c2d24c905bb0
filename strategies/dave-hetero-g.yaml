team: DaveHeteroG
description: >
  TeamBots' DaveHeteroG: an offender that lines up just behind the ball on the ball-to-goal
  line and kicks, a goalie on its goal line following the ball's y, and three markers, each
  matched to a distinct opponent and standing between it and the ball, pushed off the other
  players.
params:
  approach_gap: {value: 0.074, unit: m, doc: "the offender's spot behind the ball's centre (0.9 radii, plus the ball's radius)"}
  arrived: {value: 0.01, unit: m, doc: "the offender is at its spot within half the kick spot's radius"}
  guard_gap: {value: 0.114, unit: m, doc: "a marker stands 1.9 radii from its opponent toward the ball"}
  goalie_reach: {value: 0.27, unit: m, doc: "the goalie follows the ball's y up to this far from the centre line"}
let:
  ball_field: field_point(ball)
  # the offender's spot, stepped one radius toward my line when I am past it
  approach: ball + approach_gap * unit(ball - opp_goal)
  past_it: approach.x * attack < 0
  dest: approach + (if past_it then vec(0, if approach.y < 0 then robot_radius else -robot_radius) else vec(0, 0))
  kick_angle: angle(opp_goal - ball) + pi / 4
  near_own_line: -own_goal.x * attack < 2 * robot_radius
  # the goalie's spot on its goal line
  goalie_spot: at(-attack * (field_length / 2 - robot_radius), max(-goalie_reach, min(goalie_reach, ball_field.y)))
  # a marker's spot: guard_gap from its opponent's near surface toward the ball, pushed off
  # every other player (teammates three times as hard as opponents, each by 1/distance)
  surface(r): max(dist(r) - robot_radius, 0.001)
  face: marked - robot_radius * unit(marked)
  push_off: >-
    2 * robot_radius * (sum_of(teammates, -3 * robot_radius / surface(it) * unit(it))
    + sum_of(opponents, -robot_radius / surface(it) * unit(it)))
  guard: face + guard_gap * unit(ball - face) + push_off
  # the original marks the opponents nearest the ball first: here the three nearest are marked
  nearer_to_ball(r): count(opponents, dist(it - ball) < dist(r - ball))
roles:
  goalie:
    move: toward(goalie_spot)
    speed: 1
  offender:
    select:
      - when: dist(dest) < arrived and can_kick
        heading: heading
        speed: 0
        kick: true
      - when: dist(dest) < arrived
        doc: turn 45° off the goal line
        heading: kick_angle
        speed: 0
      - when: dist(dest) < robot_radius and near_own_line
        heading: angle(dest)
        speed: dist(dest) / robot_radius
      - heading: angle(dest)
        speed: 1
  marker:
    move: toward(guard)
    speed: 1
assign:
  - goalie: {player: 0}
  - offender: {player: 3}
  - marker: {match: opponents where nearer_to_ball(it) < 3}
