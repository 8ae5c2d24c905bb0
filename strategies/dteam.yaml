team: DTeam
description: >
  TeamBots' DTeam (David H. Johnson), a reflexive heterogeneous team with a role per player
  number: a goalie that shuffles along its goal line and charges a ball behind it, a backup
  that sits behind the ball, a forward parked at the opponents' goalie, a driver that gets
  behind the ball and charges their goal, and a centre that waits at the centre spot. The
  backup and the centre take the ball when they are the closest to it.
params:
  behind_gap: {value: 0.108, unit: m, doc: "get behind a point: 1.8 radii back from it"}
  backup_gap: {value: 0.18, unit: m, doc: "the backup's point: 3 radii behind the ball, along x"}
  crowd: {value: 0.144, unit: m, doc: "a robot's centre this near (1.4 radii between surfaces) is dodged"}
  bearing_limit: {value: 0.24, unit: rad, doc: "the driver's test of the ball's bearing (4 radii, read as an angle)"}
  shot_range: {value: 0.9, unit: m, doc: "the driver kicks within 15 radii of their goal"}
let:
  side: -attack                                    # -1 for the team defending the west goal
  # nearest teammate's surface to the ball, against my centre
  closest_to_ball: dist(ball) < min_of(teammates, dist(it - robot_radius * unit(it) - ball))
  mate: closest(teammates)
  opponent: closest(opponents)
  # get behind a point as seen from their goal, stepping around it when on the wrong side
  back_off(p): -behind_gap * unit(opp_goal - p)
  around(p): >-
    if sin(abs(angle(p) - angle(back_off(p)))) > 0 then rotate(back_off(p), pi / 2)
    else rotate(back_off(p), -pi / 2)
  behind_spot(p): p + (if dot(p, back_off(p)) > 0 then around(p) else back_off(p))
  # my heading as TeamBots reads it, in [0, 2π)
  rotation: if heading < 0 then heading + 2 * pi else heading
  # the opponent nearest their goal (their goalie), and the spot one radius past its surface
  keeper: closest(opponents, to=opp_goal)
  keeper_face: keeper - robot_radius * unit(keeper)
  offside_spot: keeper_face + robot_radius * unit(opp_goal - keeper_face)
  # the original compares raw angles, without wrapping them (its driver charges only when the
  # ball's bearing is below 0.24 rad, and turns within 22.5° of their goal's bearing)
  lined_up: abs(angle(ball) - angle(opp_goal)) < pi / 10 and angle(ball) < bearing_limit
  facing_goal: abs(rotation - angle(opp_goal)) < pi / 8
behaviours:
  dodge(to):
    doc: head for a point, unless a teammate (then an opponent) is too close
    select:
      - when: dist(mate) < crowd
        move: toward(-mate)
        speed: 1
      - when: dist(opponent) < crowd
        move: toward(-opponent)
        speed: 1
      - move: toward(to)
        speed: 1
  drive:
    doc: behind the ball and lined up, charge their goal and kick when facing it and near
    select:
      - when: lined_up
        move: toward(opp_goal)
        speed: 1
        kick: facing_goal and dist(opp_goal) < shot_range
      - use: dodge(behind_spot(ball))
roles:
  goalie:
    select:
      - when: ball.x * side > 0
        move: toward(ball)
        speed: 1
        kick: true
      - when: abs(own_goal.x) > 1.4 * robot_radius or abs(own_goal.y) > 4.25 * robot_radius
        move: toward(own_goal)
        speed: 1
      - heading: angle(vec(side, if ball.y > 0 then 7 else -7))
        speed: if abs(ball.y) < 0.15 * robot_radius then 0 else 1
  backup:
    select:
      - when: closest_to_ball
        use: drive
      - use: dodge(behind_spot(ball + vec(backup_gap * side, 0)))
  offside:
    select:
      - when: dist(opponent - keeper) > 0
        use: dodge(offside_spot)
      - move: toward(offside_spot)
        speed: 1
  driver: {use: drive}
  center:
    select:
      - when: closest_to_ball
        use: drive
      - use: dodge(behind_spot(-position))
assign:
  - goalie: {player: 0}
  - backup: {player: 1}
  - offside: {player: 2}
  - driver: {player: 3}
  - center: {player: 4}
