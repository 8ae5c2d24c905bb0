# Motor schemas and perceptual bits of the TeamBots Schema teams (Balch), shared by
# schema-demo and schema-new-hetero. A base file: no `team:`, extended by team files.
let:
  sweet: behind(ball, opp_goal, 0.06)      # 6 cm behind the ball, far side from their goal
  halfway: (own_goal + ball) / 2           # between our goal and the ball
  # the three bits of SchemaNewHetero's state
  behind_ball: ball.x * opp_goal.x > 0 and abs(ball.x) >= 0.03
  near_ball: dist(ball) < 0.05
  closest_to_ball: dist(ball) < min_of(teammates, dist(it - robot_radius * unit(it) - ball))
  avoid_team: avoid(teammates, sphere=1.0, safety=0.16)
behaviours:
  get_behind_ball:
    doc: fall back toward a point between our goal and the ball, curling around the ball
    move: 0.8*avoid_team + 1.2*swirl(ball, halfway, sphere=0.5, safety=0) + 1.0*toward(halfway)
  move_to_ball:
    doc: drive to the sweet spot, which pushes the ball toward their goal
    move: 0.8*avoid_team + 1.0*toward(sweet)
  move_to_backfield:
    doc: stay near our goal, leaning toward the ball
    move: 1.0*toward(ball) + 1.2*linear_attraction(own_goal, full=0.3, dead=0.2)
  move_downfield:
    doc: head for their goal, dodging opponents
    move: 1.0*avoid(opponents, sphere=0.2, safety=0.05) + 1.2*linear_attraction(opp_goal, full=0.3, dead=0.2)
