team: MarketQLGrid
description: >
  The paper's last team: MarketTeam with its role assignment learned by Q(lambda) over CMAC on
  the 18-value grid state. The goalie is static and the market's attacker auction stays; each
  of the other three robots chooses attacker, defender or secondary attacker for itself from
  the ball's cell, who has the ball, the role the market would give it, the cells of the three
  robots the learner covers and how many opponents stand in each of the 12 cells.
extends: market.yaml
let:
  # who the market makes attacker (the lowest C_ES heard), and the two other robots I learn with
  attacker_cost: min(c_es, min_of(teammates, it.c_es))
  learner_mate_low: min_of(teammates, if it.player > 0 and it.c_es > attacker_cost then it.player else 99)
  learner_mate_high: max_of(teammates, if it.player > 0 and it.c_es > attacker_cost then it.player else -1)
  # possession: 1 when one of us is closest to the ball (the paper's test), else 0
  ours: min(dist(ball), min_of(teammates, dist(it - ball))) <= min_of(opponents, dist(it - ball))
  # the role the market would give me among the robots left: defender (1) or support (2)
  market_role: if c_defend <= min_of(teammates, if it.player > 0 and it.c_es > attacker_cost then it.c_defend else 1000) then 1 else 2
assign:
  - goalie: {player: 0}
  - attacker: {lowest: c_es, hysteresis: 0.3, fallback: ball}
  - learn:
      actions: [attacker, defender, support]
      every: 0.5
      state:
        ball_cell: {value: cell(ball), range: [0, 12], tiles: 12}
        possession: {value: "if ours then 1 else 0", range: [0, 2], tiles: 2}
        own_role: {value: market_role, range: [1, 3], tiles: 2}
        my_cell: {value: cell(me), range: [0, 12], tiles: 12}
        mate_cell_a: {value: "sum_of(teammates, if it.player == learner_mate_low then cell(it) else 0)", range: [0, 12], tiles: 12}
        mate_cell_b: {value: "sum_of(teammates, if it.player == learner_mate_high then cell(it) else 0)", range: [0, 12], tiles: 12}
        opponents_in_0: {value: "count(opponents, cell(it) == 0)", range: [0, 5], tiles: 5}
        opponents_in_1: {value: "count(opponents, cell(it) == 1)", range: [0, 5], tiles: 5}
        opponents_in_2: {value: "count(opponents, cell(it) == 2)", range: [0, 5], tiles: 5}
        opponents_in_3: {value: "count(opponents, cell(it) == 3)", range: [0, 5], tiles: 5}
        opponents_in_4: {value: "count(opponents, cell(it) == 4)", range: [0, 5], tiles: 5}
        opponents_in_5: {value: "count(opponents, cell(it) == 5)", range: [0, 5], tiles: 5}
        opponents_in_6: {value: "count(opponents, cell(it) == 6)", range: [0, 5], tiles: 5}
        opponents_in_7: {value: "count(opponents, cell(it) == 7)", range: [0, 5], tiles: 5}
        opponents_in_8: {value: "count(opponents, cell(it) == 8)", range: [0, 5], tiles: 5}
        opponents_in_9: {value: "count(opponents, cell(it) == 9)", range: [0, 5], tiles: 5}
        opponents_in_10: {value: "count(opponents, cell(it) == 10)", range: [0, 5], tiles: 5}
        opponents_in_11: {value: "count(opponents, cell(it) == 11)", range: [0, 5], tiles: 5}
      # a goal is worth 1; a little for keeping the ball in their half between goals
      reward: {goal_for: 1, goal_against: -1, shaping: 0.002 * attack * ball_field.x}
      learner: {alpha: 0.1, gamma: 0.99, lam: 0.8, epsilon: 0.05, traces: peng, approximator: cmac, coding: separate, tilings: 4}
      model: models/market-ql-grid.npz
