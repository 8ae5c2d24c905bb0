# The potential-field roles shared by the paper's teams (static, riy, market and the learning
# teams): goalie, attacker, defender and secondary attacker. The teams differ only in how roles
# are assigned, as in the paper. The paper tuned its field weights with a genetic algorithm and
# does not print them; the weights below are ours (docs/teams.md).
params:
  push_depth: {value: 0.05, unit: m, doc: how far behind the ball the attacker aims when pushing}
  approach: {value: 0.18, unit: m, doc: how far behind the ball the attacker lines up}
  shot_range: {value: 1.1, unit: m, doc: a kicked ball rolls 1.25 m; shoot from closer}
  support_back: {value: 0.45, unit: m}
  support_wide: {value: 0.35, unit: m}
let:
  # where things are
  ball_field: field_point(ball)                      # the ball's absolute position
  ball_to_goal: opp_goal - ball
  lined_up: angle_between(ball, ball_to_goal) < 0.5  # I am behind the ball, facing their goal
  push_point: behind(ball, opp_goal, push_depth)
  approach_point: behind(ball, opp_goal, approach)
  defence_point: (own_goal + ball) / 2               # the paper's clear_defense point
  crowd: avoid(teammates, sphere=0.3, safety=0.13)
  # the goalie's spot: 10 cm out, sliding with the ball across the mouth
  goal_spot: own_goal + vec(0.1 * attack, clamp(0.6 * ball_field.y, -0.2, 0.2))
  danger: dist(ball - own_goal) < 0.45
behaviours:
  push_ball:
    doc: drive through the ball toward their goal, shooting when close and lined up
    move: toward(push_point)
    kick: can_kick and angle_between(ball, ball_to_goal) < 0.3 and dist(opp_goal) < shot_range
  get_behind_ball:
    doc: curl around the ball to the spot behind it, away from teammates
    move: 1.0 * toward(approach_point) + 1.2 * swirl(ball, approach_point, sphere=0.25) + 0.6 * crowd
  shoot:
    select:
      - when: lined_up
        use: push_ball
      - use: get_behind_ball
roles:
  goalie:
    doc: hold the mouth; clear the ball when it comes close
    select:
      - when: danger and dist(ball) < 0.3
        move: toward(behind(ball, opp_goal, 0.06))
        kick: can_kick
      - move: 2 * linear_attraction(goal_spot, full=0.15, dead=0.01)
        speed: min(1, 4 * dist(goal_spot))
  attacker:
    doc: take the ball to their goal and shoot
    use: shoot
  defender:
    doc: stand between our goal and the ball; clear it away from our goal
    select:
      - when: dist(ball) < 0.2 and angle_between(ball, own_goal) > 1.6
        move: toward(ball + 0.1 * unit(ball - own_goal))   # through the ball, away from our goal
        kick: can_kick
      - move: toward(defence_point) + 0.8 * crowd
        speed: min(1, 3 * dist(defence_point))
  support:
    doc: the secondary attacker holds a place behind the attacker, wide on its own side
    move: 1.2 * linear_attraction(ball - vec(support_back * attack, if ball_field.y > position.y then support_wide else -support_wide), full=0.2, dead=0.03) + 0.8 * crowd
