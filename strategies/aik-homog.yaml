team: AIKHomoG
description: >
  TeamBots' AIKHomoG (Younes): homogeneous, roles emerge. A robot attacks unless a teammate is
  better placed; the others are pulled by inverse-square fields to a goalie spot and two
  offensive spots, pushed by teammates and walls, and steer around players with a
  free-direction avoider. One of the strongest TeamBots teams.
params:
  reach: {value: 0.3, unit: m, doc: RANGE}
  margin: {value: 0.02, unit: m, doc: MARGIN}
  kick_offset: {value: 0.0424, unit: m, doc: "RADIUS / sqrt(2): the kick position behind the ball"}
let:
  forward: vec(attack, 0)
  ball_field: field_point(ball)
  # am I the attacker? Not if a teammate is better placed
  ball_behind_me: ball.x * attack < 0
  attacker: >-
    not any(teammates, ((it.x - ball.x) * attack < 0 and ball_behind_me and dist(it - ball) < reach)
    or (dist(ball) >= reach and dist(it - ball) < dist(ball) - margin))
  # the goalie spot slides along the mouth with the ball's bearing, or sits at a post
  goalie_x: -attack * (field_length / 2 - robot_radius)
  ball_behind_goalie: (ball_field.x - goalie_x) * attack < 0
  post_side: if ball_field.y > 0 then 1 else -1
  slide: if ball_behind_goalie then post_side else sin(angle(ball_field - vec(goalie_x, 0)))
  goalie_spot: at(goalie_x, slide * goal_width / 2)
  spot_north: at(attack * 0.4 * field_length, goal_width / 2 + robot_radius)
  spot_south: at(attack * 0.4 * field_length, -(goal_width / 2 + robot_radius))
  at_a_spot: dist(goalie_spot) < margin or dist(spot_north) < margin or dist(spot_south) < margin
  pull: >-
    (if any(teammates, dist(it - goalie_spot) < margin) then vec(0, 0) else inverse_square(goalie_spot, 2.0))
    + (if any(teammates, dist(it - spot_north) < margin) then vec(0, 0) else inverse_square(spot_north, 2.0))
    + (if any(teammates, dist(it - spot_south) < margin) then vec(0, 0) else inverse_square(spot_south, 2.0))
  force: >-
    if at_a_spot then vec(0, 0)
    else sum_of(teammates, inverse_square(it, -1.0)) + walls(1.0) + pull
  # the attacker aims through the free direction toward their goal: every player nearer
  # than the goal and nearer to it than me counts (the reach is the goal's distance)
  free_goal: free_direction(opp_goal, others, reach=dist(opp_goal))
  aim: if angle_between(free_goal, forward) <= pi / 6 then free_goal else opp_goal
  side_step: rotate(unit(ball), pi / 2)
  # the spot kick_offset behind the ball from a target, turned around the ball to 90° from
  # my line to it when I am on the wrong side
  kick_spot_for(target): >-
    ball + (if dot(ball, kick_offset * unit(ball - target)) > 0
      then (if dot(side_step, unit(ball - target)) > 0 then kick_offset * side_step else -kick_offset * side_step)
      else kick_offset * unit(ball - target))
  kick_position: kick_spot_for(aim)
  # lined up: the kick spot for the free direction itself
  shot_position: kick_spot_for(free_goal)
roles:
  robot:
    select:
      - when: attacker
        select:
          - when: not can_kick
            move: free_direction(kick_position, others, reach=reach)
            speed: 1
          - when: angle_between(free_goal, ball) > pi / 12
            # as in the original: the negated angle of the free direction (reflected about x)
            heading: -angle(free_goal)
            speed: 1
          - heading: angle(shot_position)
            speed: 1
            kick: true
      - when: dist(force) < 1
        heading: angle(ball)
        speed: 0
      - move: free_direction(force, others, reach=reach)
        speed: 0.5
assign:
  - robot: {rest: true}
