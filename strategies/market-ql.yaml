team: MarketQL
description: >
  The paper's first learning team (Kose et al. 2004): MarketTeam with its role assignment
  learned by Q(lambda) over CMAC on a 33-value state. The goalie is static and the market's
  attacker auction stays; each of the other three robots chooses attacker, defender or
  secondary attacker for itself from the distance and direction of the ball, both goals, its
  4 teammates and the 5 opponents (24 values), its teammates' broadcast costs for scoring and
  defending (8) and which player is closest to the ball (1).
extends: market.yaml
let:
  nearest_mate_to_ball: min_of(teammates, dist(it - ball))
  closest_to_ball: if dist(ball) <= nearest_mate_to_ball then player else max_of(teammates, if dist(it - ball) <= nearest_mate_to_ball then it.player else -1)
assign:
  - goalie: {player: 0}
  - attacker: {lowest: c_es, hysteresis: 0.3, fallback: ball}
  - learn:
      actions: [attacker, defender, support]
      every: 0.5
      # directions are mirrored by `attack`, so a state means the same from either end
      state:
        ball_distance: {value: dist(ball), range: [0, 3.2], tiles: 8}
        ball_angle: {value: "angle(vec(attack * ball.x, ball.y))", range: [-3.1416, 3.1416], tiles: 8}
        own_goal_distance: {value: dist(own_goal), range: [0, 3.2], tiles: 8}
        own_goal_angle: {value: "angle(vec(attack * own_goal.x, own_goal.y))", range: [-3.1416, 3.1416], tiles: 8}
        opp_goal_distance: {value: dist(opp_goal), range: [0, 3.2], tiles: 8}
        opp_goal_angle: {value: "angle(vec(attack * opp_goal.x, opp_goal.y))", range: [-3.1416, 3.1416], tiles: 8}
        teammate_distance: {each: teammates, value: dist(it), range: [0, 3.2], tiles: 8}
        teammate_angle: {each: teammates, value: "angle(vec(attack * it.x, it.y))", range: [-3.1416, 3.1416], tiles: 8}
        opponent_distance: {each: opponents, value: dist(it), range: [0, 3.2], tiles: 8}
        opponent_angle: {each: opponents, value: "angle(vec(attack * it.x, it.y))", range: [-3.1416, 3.1416], tiles: 8}
        teammate_score_cost: {each: teammates, value: it.c_es, range: [0, 15], tiles: 8}
        teammate_defence_cost: {each: teammates, value: it.c_defend, range: [0, 15], tiles: 8}
        closest_to_ball: {value: closest_to_ball, range: [0, 5], tiles: 5}
      # a goal is worth 1; a little for keeping the ball in their half between goals
      reward: {goal_for: 1, goal_against: -1, shaping: 0.002 * attack * ball_field.x}
      learner: {alpha: 0.1, gamma: 0.99, lam: 0.8, epsilon: 0.05, traces: peng, approximator: cmac, coding: separate, tilings: 4}
      model: models/market-ql.npz
